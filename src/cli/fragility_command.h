// railquake coupled STUDY: one coupled run of a fragility study's sub case, with time series
// (railquake fragility / study: study_command.h).
#pragma once

#include <filesystem>
#include <string>

#include "railquake/study/fragility_study.h"

namespace CLI {
class App;
}

namespace railquake::cli {

struct FragilityArguments {
  std::string study;
  std::string out_dir = "results";
  int jobs = 0;
  bool plot = true;
  // coupled: one run
  std::string motion, variant;
  int sub_case = 0;
  double pga_gal = 0.0;
  int car = 1;  // whose time series (1-based, front car first)
  bool leaders = false;  // --leaders: IdaOptions::count_leaders in the report and the JSON
};

// One coupled run of a study with its time series and verdicts: DIR/<stem>_series.csv,
// DIR/<stem>.json and the figure DIR/<stem>.png/.svg. 0 ok, 1 solver or writing failure,
// 2 a name or index not in the study. leaders: the run counts what set its steps and failed
// its Newton iterations (IdaOptions::count_leaders; the same run to the bit).
int write_coupled_output(const FragilityStudy& st, const SeriesOutput& o, const std::filesystem::path& dir,
                         const std::string& stem, bool plot, bool leaders = false);
// 0 ok, 1 failure (a solver failure, writing), 2 bad input.
int run_fragility_command(const FragilityArguments& args);

}  // namespace railquake::cli
