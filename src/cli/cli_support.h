// Internal to the CLI: writing result files and running the figure scripts.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>
#include <system_error>
#include <vector>

#include "railquake/io/model_file.h"  // ModelError

namespace railquake::cli {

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

// Writes `text` whole: into "<path>.tmp" beside it, then renamed over `path` (atomic on
// POSIX within one file system), so that a reader never sees a half-written file and an
// interrupted run leaves the previous file intact. false with one message on stderr.
// Every result file of every command goes through here.
inline bool write_text(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) {
      std::cerr << "railquake: error: could not write " << tmp.string() << "\n";
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::cerr << "railquake: error: could not rename " << tmp.string() << " to " << path.string() << ": "
              << ec.message() << "\n";
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    return false;
  }
  return true;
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
  return 2;
}

}  // namespace railquake::cli
