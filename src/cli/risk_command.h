// railquake risk RISK.yaml [--out DIR]: seismic risk of the line, hazard x fragility
// (analysis/risk.h): per (variant, motion) the event tree's annual frequencies and
// probabilities, expected damaged cars and loss per year; with a units file the per-unit
// frequencies and their line totals. --out DIR writes risk.json and risk_units.csv.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace railquake::cli {

struct RiskArguments {
  std::string file;
  std::string out_dir;  // empty: print only
};

// 0 ok; 1 a motion whose derailment curve is not fitted (left out, named on stderr) or a
// file could not be written; 2 bad input.
int run_risk_command(const RiskArguments& args);

}  // namespace railquake::cli
