#include "railquake/integrators/sundials_library.h"

#include <dlfcn.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <ida/ida.h>
#include <sundials/sundials_version.h>

namespace railquake {

namespace fs = std::filesystem;

std::string SundialsLibrary::label() const {
  std::string s = version.empty() ? std::string("unknown version") : version;
  s += optimised() ? " optimised (" : " NOT optimised (";
  s += path.empty() ? std::string("library path unknown") : path;
  s += optimised() ? ": " + stamp : std::string(": no scripts/build-sundials stamp beside it");
  return s + ")";
}

namespace {

SundialsLibrary inspect() {
  SundialsLibrary lib;
  char buf[64] = {};
  if (SUNDIALSGetVersion(buf, static_cast<int>(sizeof buf)) == 0) lib.version = buf;
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&IDACreate), &info) != 0 && info.dli_fname != nullptr) {
    std::error_code ec;
    const fs::path p = fs::canonical(info.dli_fname, ec);
    lib.path = ec ? std::string(info.dli_fname) : p.string();
    // build-sundials installs into PREFIX/lib and writes PREFIX/.railquake-built.
    const fs::path stamp = fs::path(lib.path).parent_path().parent_path() / ".railquake-built";
    std::ifstream in(stamp);
    std::string line;
    if (in && std::getline(in, line)) lib.stamp = line;
  }
  return lib;
}

}  // namespace

const SundialsLibrary& linked_sundials() {
  static const SundialsLibrary lib = inspect();
  return lib;
}

}  // namespace railquake
