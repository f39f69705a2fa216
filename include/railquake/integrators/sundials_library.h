// Which SUNDIALS this process runs on: read from the library actually loaded (its path,
// from the dynamic linker, and its version, from SUNDIALS itself), not from what CMake
// found at configure time. "optimised" means the library lies in a prefix that
// scripts/build-sundials built (its stamp file, which records the flags, is beside it);
// Debian's libsundials is compiled without optimisation.
#pragma once

#include <string>

namespace railquake {

struct SundialsLibrary {
  std::string version;  // SUNDIALSGetVersion, e.g. "6.4.1"
  std::string path;     // the loaded libsundials_ida, symlinks resolved; "" if unknown
  std::string stamp;    // scripts/build-sundials' stamp text; "" if there is none
  bool optimised() const { return !stamp.empty(); }
  // One line: "6.4.1 optimised (/opt/.../libsundials_ida.so.6.1.1: built from ... with -O3 ...)"
  // or "6.4.1 NOT optimised (/usr/lib/.../libsundials_ida.so.6...: no build-sundials stamp)".
  std::string label() const;
};

// Computed once per process.
const SundialsLibrary& linked_sundials();

}  // namespace railquake
