// railquake fit COUNTS.csv: lognormal fragility fits of anyone's counts.
#pragma once

#include <cstdint>
#include <string>

namespace CLI {
class App;
}

namespace railquake::cli {

struct FitArguments {
  std::string counts;
  int bootstrap = 0;
  std::uint64_t seed = 1;
  std::string out_dir;  // empty: print only
};

int run_fit_command(const FitArguments& args);  // 0 ok, 1 a fit did not converge, 2 bad input

}  // namespace railquake::cli
