// libFuzzer harness of one reader (tests/fuzz/fuzz_targets.h), chosen at compile time by
// RAILQUAKE_FUZZ_TARGET. Built by the "fuzz" preset (clang, -fsanitize=fuzzer,address,
// undefined) and run by tests/fuzz/run-fuzzers, seeded with the shipped files.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  railquake::fuzz::parse(RAILQUAKE_FUZZ_TARGET, std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
