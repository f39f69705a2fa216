// The hash of reproducibility records: a model's source_hash, a vehicle file's hash, and a
// study case's input hash (FNV-1a 64 of the bytes, written as 16 hex digits).
#pragma once

#include <cstdint>
#include <string>

namespace railquake {

// FNV-1a 64-bit hash of the bytes.
std::uint64_t fnv1a64(const std::string& bytes);

// h as 16 lower-case hex digits (the store's input_hash column).
std::string hash_hex(std::uint64_t h);

// "railquake <version> (<git describe>)": the code in every reproducibility record (a study
// case's code_version and input hash, the key of a cached wave).
std::string railquake_code_identity();

}  // namespace railquake
