// railquake command line: the commands are in the registry (commands.cpp, one file each);
// this parses, runs the one parsed, and turns every exception into a message.
//   railquake --version
//   railquake run MODEL.yaml [--integrator ida|newmark] [--out DIR] [--t-end T]
//   railquake shake-table STUDY.yaml [--out DIR] [--jobs N] [--no-plot]
//   railquake motion info|spectrum FILE [...], railquake motion synth TARGET --seed N --out FILE
//   railquake line generate --seed N --out FILE, railquake line-response STUDY [--out] [--jobs]
//   railquake section --line F --from A --to B [--track], railquake fit COUNTS.csv [--bootstrap N]
//   railquake study plan|run|status|report STUDY [--out DIR] [--jobs N], railquake fragility STUDY
//   railquake coupled STUDY --motion M --sub-case K [--pga-gal X] [--car C]
//   railquake risk RISK.yaml [--out DIR]
// Exit status (command_registry.h): 0 success; 1 the solver (or writing the results) failed;
// 2 bad input (model file, command line, output directory), with "file:line:col: error: ..."
// on stderr. A derailment is a result, not an error: a run that derails exits 0.
// Every exception is caught here: bad input never crashes the program.
#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "command_registry.h"
#include "railquake/integrators/sundials_library.h"
#include "railquake/version.h"

namespace {

std::string version_text() {
  // The SUNDIALS actually loaded (path, version, and whether scripts/build-sundials
  // built it), not what CMake found at configure time.
  return std::string("railquake ") + railquake::kVersion + "\nSUNDIALS " + railquake::linked_sundials().label();
}

int run_cli(int argc, char** argv) {
  using namespace railquake::cli;
  CLI::App app{"railquake: train-structure seismic derailment simulation", "railquake"};
  app.set_version_flag("--version", version_text(), "Print the version and SUNDIALS build");
  CommandRegistry registry(app);
  register_commands(registry);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help/version to stdout, errors to stderr
    return code == 0 ? kExitOk : kExitBadInput;
  }
  return registry.run_parsed();
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run_cli(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "railquake: internal error: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "railquake: internal error: unknown exception\n";
  }
  return railquake::cli::kExitFailure;
}
