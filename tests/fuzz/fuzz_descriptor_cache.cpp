// Fuzzes kintraj::pipeline::descriptor_cache::load on an arbitrary entry file.  A corrupt
// or truncated entry must read as a miss (nullopt), never throw, crash or allocate
// absurdly.  Property: an entry that loads stores back byte for byte.
#include <fstream>
#include <iterator>
#include <string>

#include "fuzz_support.hpp"
#include "kintraj/pipeline/descriptor_cache.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) { return 0; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kintraj;
  const pipeline::descriptor_cache cache(fuzz::scratch() / "cache");
  const std::string key = "fuzz";
  const auto entry = cache.entry(key);
  fuzz::put(entry, std::string_view(reinterpret_cast<const char*>(data), size));
  const auto v = cache.load(key);  // no exception is documented: every failure is a miss
  if (!v) return 0;
  cache.store(key, *v);
  std::ifstream in(entry, std::ios::binary);
  const std::string again{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  fuzz::require(again == std::string(reinterpret_cast<const char*>(data), size), "a loaded entry stores back identically");
  return 0;
}
