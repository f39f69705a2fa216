// railquake line generate | section | line-response: the structure commands of the CLI
// (line-response is `railquake study run` of a line_response study: study_command.h).
#pragma once

#include <cstdint>
#include <string>

namespace CLI {
class App;
}

namespace railquake::cli {

struct StructureArguments {
  std::string command;  // "generate", "section"
  // line generate
  std::uint64_t seed = 1;
  double length = 6300.0;
  int river_bridges = 4, over_bridges = 4;
  std::string out_file;
  // section
  std::string line_file;
  double x_from = 0.0, x_to = 0.0, seismic_coefficient = 0.3;
  bool track = false;
};

// 0 ok, 1 failure (a solver failure, writing), 2 bad input.
int run_structure_command(const StructureArguments& args);

}  // namespace railquake::cli
