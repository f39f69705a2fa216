#include "railquake/base/hash.h"

#include <cstdio>

#include "railquake/git_info.h"
#include "railquake/version.h"

namespace railquake {

std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV offset basis
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;  // FNV prime
  }
  return h;
}

std::string hash_hex(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string railquake_code_identity() {
  return std::string("railquake ") + kVersion + " (" + kGitDescribe + ")";
}

}  // namespace railquake
