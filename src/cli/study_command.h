// railquake study plan|run|status|report STUDY, and railquake fragility STUDY (= study run):
// the study engine's commands (study/study_engine.h). The store is OUT/study.sqlite.
#pragma once

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace railquake {
struct FragilityStudy;
}

namespace railquake::cli {

struct StudyArguments {
  std::string command;  // "plan", "run", "status", "report"
  std::string study;
  std::string out_dir;  // default: out/<study file stem>
  int jobs = 0;         // 0: all cores
  bool plot = true;
  bool retry_failed = false;
  bool verbose = false;  // a line per coupled run on stderr
  // --sub-cases: run (or plan, report) these sub cases instead of the file's. Not part of
  // the cases' hashes: a reduced run fills the same store that the full study then reuses.
  std::vector<int> sub_cases;
};



// The study file with --sub-cases applied (std::invalid_argument when one is out of range).
FragilityStudy load_study_for(const StudyArguments& args);
// 0 ok, 1 failure (failed or missing cases, writing), 2 bad input.
int run_study_command(const StudyArguments& args);

// The MPI runner (study_mpi.cpp): true when this process was started by mpirun with more
// than one rank and the build has MPI; it then runs the whole `study run` (rank 0 the one
// writer of the store, the others workers) and sets *exit_code.
bool run_study_under_mpi(const StudyArguments& args, int* exit_code);

}  // namespace railquake::cli
