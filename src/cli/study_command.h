// railquake study plan|run|status|report STUDY, railquake fragility STUDY (= study run) and
// railquake shake-table STUDY (= study run of a shake-table study): the engine's commands
// (study/study_engine.h) for every study kind, chosen by the file's `study:` (study_kinds.cpp).
// The store is OUT/study.sqlite.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "railquake/study/case_store.h"
#include "railquake/study/study_kind.h"

namespace railquake::cli {

struct StudyArguments {
  std::string command;  // "plan", "run", "status", "report"
  std::string study;
  std::string out_dir;  // default: out/<study file stem>
  int jobs = 0;         // 0: all cores
  bool plot = true;
  bool retry_failed = false;
  bool verbose = false;  // a line per run of a case on stderr
  // --sub-cases (fragility): run (or plan, report) these sub cases instead of the file's. Not
  // part of the cases' hashes: a reduced run fills the same store that the full study then reuses.
  std::vector<int> sub_cases;
};

// The CLI's side of a study kind: the library kind, and how the commands show and report it.
struct CliStudy {
  std::unique_ptr<StudyKind> kind;
  // `study plan`: the cases and a cost estimate (store: null when there is none yet).
  // Empty: one line per case (key, input hash, state).
  std::function<void(const CaseStore* store, int jobs)> print_plan;
  // `study status`, after the counts: what is left to run (may be empty).
  std::function<void(const CaseStore& store, int jobs)> print_remaining;
  // `study report`: the result files and figures from the store; 0, or 1 when cases are
  // missing, a case failed, or writing failed.
  std::function<int(CaseStore& store, const std::filesystem::path& out, bool plot)> report;
  // After `study run`: what the run adds to the report (fragility: the series runs); empty: report.
  std::function<int(CaseStore& store, const std::filesystem::path& out, bool plot)> after_run;
};

// The study of a file, by its `study:` kind; ModelError for a bad file, std::invalid_argument
// for an option that does not apply to the kind.
CliStudy load_cli_study(const StudyArguments& args);
// The kinds' loaders (each in its kind's file).
CliStudy load_fragility_cli_study(const StudyArguments& args);
CliStudy load_shake_table_cli_study(const StudyArguments& args);
CliStudy load_line_response_cli_study(const StudyArguments& args);

// The CliStudy of a kind that has no sub cases and one report function (shake table, line
// response): `what` names it in the message for --sub-cases.
template <class Kind, class Study>
CliStudy simple_cli_study(const StudyArguments& a, const char* what, Study study,
                          int (*report)(const Kind&, const CaseStore&, const std::filesystem::path&, bool)) {
  if (!a.sub_cases.empty()) throw std::invalid_argument(std::string("--sub-cases: a ") + what + " study has no sub cases");
  auto kind = std::make_unique<Kind>(std::move(study));
  const Kind* k = kind.get();  // lives as long as the CliStudy holds it
  CliStudy s;
  s.kind = std::move(kind);
  s.report = [k, report](CaseStore& store, const std::filesystem::path& out, bool plot) { return report(*k, store, out, plot); };
  return s;
}

std::filesystem::path study_out_dir(const StudyArguments& a);
int run_study_command(const StudyArguments& args);
// Under mpirun: true with *exit_code set when this process is one of several ranks.
bool run_study_under_mpi(const StudyArguments& args, int* exit_code);

}  // namespace railquake::cli
