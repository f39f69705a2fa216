// railquake study plan|run|status|report STUDY, and railquake fragility STUDY (= study run):
// the study engine's commands (study/study_engine.h). The store is OUT/study.sqlite.
#pragma once

#include <string>

namespace CLI {
class App;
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
};

void add_study_commands(CLI::App& app, StudyArguments& args);
// 0 ok, 1 failure (failed or missing cases, writing), 2 bad input.
int run_study_command(const StudyArguments& args);

// The MPI runner (study_mpi.cpp): true when this process was started by mpirun with more
// than one rank and the build has MPI; it then runs the whole `study run` (rank 0 the one
// writer of the store, the others workers) and sets *exit_code.
bool run_study_under_mpi(const StudyArguments& args, int* exit_code);

}  // namespace railquake::cli
