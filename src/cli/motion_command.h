// railquake motion info | spectrum | synth: the ground-motion commands of the CLI.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace railquake::cli {

struct MotionArguments {
  std::string command;  // info, spectrum, synth
  std::string file;     // record (info, spectrum) or target file (synth)
  std::string format = "auto";
  std::string units;    // two-column files
  std::string out_dir = "results";
  std::string out_file;  // synth
  bool plot = true;
  // info
  bool baseline = true;
  int baseline_degree = 6;
  std::vector<double> band_pass;  // [low, high] Hz, 0 = none
  std::vector<double> dominance_band;
  double dominance_window = 0.0;
  std::optional<double> pga_gal;  // scale first
  // spectrum
  double damping = 0.05;
  double t_min = 0.01, t_max = 10.0;
  int points = 100;
  bool peer_procedure = false;
  // synth
  std::optional<unsigned long long> seed;
};

// Adds `motion` with its three subcommands to app; `args` receives the values.
// Runs the parsed command: 0 ok, 1 failure (synthesis outside its tolerance, writing), 2 bad input.
int run_motion_command(const MotionArguments& args);

}  // namespace railquake::cli
