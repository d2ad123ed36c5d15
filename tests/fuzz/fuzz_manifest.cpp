// Fuzzes kintraj::io::read_manifest, checking sources against a scratch folder
// that holds sequence folders seq_a, seq_b and tracks files t1.csv, t2.csv.
// Property: what reads writes back and reads to the same entries.
#include "fuzz_support.hpp"
#include "kintraj/io/manifest.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  namespace fs = std::filesystem;
  const fs::path root = kintraj::fuzz::scratch() / "dataset";
  for (const char* d : {"seq_a", "seq_b"}) fs::create_directories(root / d);
  for (const char* f : {"t1.csv", "t2.csv"}) kintraj::fuzz::put(root / f, "track_id,frame,x,y,z,u,v\n");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kintraj;
  const auto in = fuzz::put_input("dataset/manifest.csv", data, size);
  return fuzz::expect_only_kintraj_errors([&] {
    const io::manifest m = io::read_manifest(in, size % 2 == 0);
    fuzz::require(!m.entries.empty(), "a manifest that reads lists videos");
    try {
      io::write_manifest(fuzz::scratch() / "dataset/again.csv", m);
    } catch (const kintraj::invalid_argument&) {
      return;  // documented: fields holding a comma or newline cannot be written
    }
    const io::manifest g =
        fuzz::must("re-read manifest", [&] { return io::read_manifest(fuzz::scratch() / "dataset/again.csv", false); });
    fuzz::require(g.kind == m.kind && g.entries.size() == m.entries.size(), "manifest round trip keeps kind and count");
    for (std::size_t i = 0; i < m.entries.size(); ++i)
      fuzz::require(g.entries[i].source.generic_string() == m.entries[i].source.generic_string() &&
                        g.entries[i].subject == m.entries[i].subject && g.entries[i].gesture == m.entries[i].gesture,
                    "manifest round trip keeps every entry");
  });
}
