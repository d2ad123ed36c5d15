// Replays fuzz inputs through the harnesses without libFuzzer, so every build with
// tests checks the seed corpora and the saved regression inputs:
//   kintraj_fuzz_replay HARNESS FILE_OR_FOLDER...
// Each harness is compiled with its entry points renamed (see CMakeLists.txt).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#define KINTRAJ_FUZZ_HARNESSES(X) \
  X(frame_pair) X(pfm) X(flo) X(camera) X(trajectory_csv) X(manifest) X(sequence) X(msrc12_csv) \
  X(msrc12_tagstream) X(msrc12_convert) X(descriptor_cache)

#define KINTRAJ_FUZZ_DECLARE(name)                                                \
  extern "C" int kintraj_fuzz_init_##name(int*, char***);                         \
  extern "C" int kintraj_fuzz_one_##name(const std::uint8_t*, std::size_t);
KINTRAJ_FUZZ_HARNESSES(KINTRAJ_FUZZ_DECLARE)

namespace {
struct harness {
  const char* name;
  int (*init)(int*, char***);
  int (*one)(const std::uint8_t*, std::size_t);
};
#define KINTRAJ_FUZZ_ENTRY(name) {#name, kintraj_fuzz_init_##name, kintraj_fuzz_one_##name},
const harness harnesses[] = {KINTRAJ_FUZZ_HARNESSES(KINTRAJ_FUZZ_ENTRY)};
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: kintraj_fuzz_replay HARNESS FILE_OR_FOLDER...\n");
    return 2;
  }
  const auto h = std::find_if(std::begin(harnesses), std::end(harnesses),
                              [&](const harness& x) { return std::strcmp(x.name, argv[1]) == 0; });
  if (h == std::end(harnesses)) {
    std::fprintf(stderr, "kintraj_fuzz_replay: unknown harness '%s'\n", argv[1]);
    return 2;
  }
  std::vector<std::filesystem::path> inputs;
  for (int i = 2; i < argc; ++i) {
    const std::filesystem::path p = argv[i];
    if (std::filesystem::is_directory(p)) {
      for (const auto& e : std::filesystem::directory_iterator(p))
        if (e.is_regular_file()) inputs.push_back(e.path());
    } else if (std::filesystem::is_regular_file(p)) {
      inputs.push_back(p);
    } else {
      std::fprintf(stderr, "kintraj_fuzz_replay: %s: not found\n", p.c_str());
      return 2;
    }
  }
  if (inputs.empty()) {
    std::fprintf(stderr, "kintraj_fuzz_replay: no inputs\n");
    return 2;
  }
  std::sort(inputs.begin(), inputs.end());
  h->init(&argc, &argv);
  for (const auto& p : inputs) {
    std::ifstream in(p, std::ios::binary);
    const std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    std::printf("%s %s (%zu bytes)\n", h->name, p.filename().c_str(), bytes.size());
    std::fflush(stdout);
    h->one(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
  std::printf("%zu inputs ran without a crash\n", inputs.size());
  return 0;
}
