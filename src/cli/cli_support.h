// Internal to the CLI: writing result files and running the figure scripts.
#pragma once

#include "command_registry.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "railquake/io/model_file.h"  // ModelError

namespace railquake::cli {

// Seconds as h:mm:ss (progress lines, estimates).
inline std::string hms(double s) {
  char buf[32];
  const long t = static_cast<long>(s + 0.5);
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  return buf;
}

// The first keys of a study's cases missing from its store, after their count.
inline void print_missing(const std::vector<std::string>& missing, const char* what) {
  if (missing.empty()) return;
  std::printf("%zu %s missing from the store\n", missing.size(), what);
  for (std::size_t k = 0; k < missing.size() && k < 10; ++k) std::printf("  missing: %s\n", missing[k].c_str());
}

// One shell word: in single quotes, each ' written as '\''.
inline std::string shell_word(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Creates `dir` (and parents); false with one message on stderr when it cannot.
inline bool make_directory(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    std::cerr << "railquake: error: cannot create output directory '" << dir.string() << "'"
              << (ec ? ": " + ec.message() : std::string()) << "\n";
    return false;
  }
  return true;
}

// Writes a set of result files whole: every text into "<path>.tmp" beside its file first;
// only when all of them are on disk are they renamed over their paths (each rename atomic
// on POSIX within one file system). A write that fails (a full disk) removes every
// temporary file and leaves all the previous files as they were, so a set is never half
// old and half new; only a rename failing between two renames could split it (it names the
// file). false with one message on stderr. Every result file of every command goes
// through here.
inline bool write_texts(const std::vector<std::pair<std::filesystem::path, std::string>>& files) {
  auto tmp_of = [](std::filesystem::path p) { return p += ".tmp"; };
  auto remove_temps = [&](std::size_t from, std::size_t to) {  // files [from, to)
    for (std::size_t k = from; k < to; ++k) {
      std::error_code ignored;
      std::filesystem::remove(tmp_of(files[k].first), ignored);
    }
  };
  for (std::size_t k = 0; k < files.size(); ++k) {
    const std::filesystem::path tmp = tmp_of(files[k].first);
    std::ofstream out(tmp, std::ios::binary);
    out << files[k].second;
    out.close();
    if (!out) {
      std::cerr << "railquake: error: could not write " << tmp.string() << "\n";
      remove_temps(0, k + 1);
      return false;
    }
  }
  for (std::size_t k = 0; k < files.size(); ++k) {
    std::error_code ec;
    std::filesystem::rename(tmp_of(files[k].first), files[k].first, ec);
    if (ec) {
      std::cerr << "railquake: error: could not rename " << tmp_of(files[k].first).string() << " to "
                << files[k].first.string() << ": " << ec.message() << "\n";
      remove_temps(k, files.size());  // those before k are in place already
      return false;
    }
  }
  return true;
}

// One file: write_texts of a set of one.
inline bool write_text(const std::filesystem::path& path, const std::string& text) {
  return write_texts({{path, text}});
}

// Runs studies/<script> with Debian's python (where python3-matplotlib lives); a failure is
// a warning (the numbers are written already), never an error.
inline bool run_figure_script(const std::string& script, const std::vector<std::string>& arguments) {
  const std::string path = std::string(RAILQUAKE_STUDIES_DIR) + "/" + script;
  const std::string python =
      std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  std::string cmd = python + " " + shell_word(path);
  for (const std::string& a : arguments) cmd += " " + shell_word(a);
  const int status = std::system(cmd.c_str());
  if (status == 0) return true;
  // Blame matplotlib only when it is the cause: the script's own message is above.
  const std::string probe = python + " -c 'import matplotlib' >/dev/null 2>&1";
  const bool has_matplotlib = std::system(probe.c_str()) == 0;
  std::cerr << "railquake: warning: the figure was not made ("
            << (has_matplotlib ? "the figure script failed, see its message above"
                               : "needs python3-matplotlib")
            << "; the numbers are written): " << cmd << "\n";
  return false;
}

// Runs a command; bad input it throws (a ModelError with its location, or an invalid
// argument) is one message on stderr and exit status 2.
inline int run_guarded(const std::function<int()>& command) {
  try {
    return command();
  } catch (const ModelError& e) {
    std::cerr << e.what() << "\n";
  } catch (const std::invalid_argument& e) {
    std::cerr << "railquake: error: " << e.what() << "\n";
  }
  return kExitBadInput;
}

}  // namespace railquake::cli
