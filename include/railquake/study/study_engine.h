// The study engine (studies.md "The study engine"), for every study kind (study_kind.h):
// plans the kind's cases, runs those its store does not hold yet on a thread pool, commits
// each case to the store as soon as it is finished, and says what the store holds.
//
// A case's result depends only on its inputs, never on the thread that ran it nor on the
// others, so the store is the same for any number of threads (and of MPI ranks: src/cli/
// study_mpi.cpp drives the same run_case and commits from one writer).
//
// Resume: a case whose stored row is done (or failed, unless retry_failed) with the planned
// input hash is reused; a row that is running (the study was killed while it ran), stale
// (another hash: the model, the inputs or the code changed) or missing is run.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "railquake/study/case_store.h"
#include "railquake/study/study_kind.h"

namespace railquake {

// What the store holds for each planned case.
enum class CaseState { missing = 0, running = 1, stale = 2, done = 3, failed = 4 };
const char* to_string(CaseState s);

// The state of a planned case of `kind` whose stored record is `stored` (null: none).
CaseState case_state(const PlannedCase& planned, const CaseRecord* stored, const std::string& kind);
// Whether a case in that state is run (missing, running, stale; failed with retry_failed).
bool needs_run(CaseState s, bool retry_failed);

struct CaseRow {
  PlannedCase planned;
  CaseState state = CaseState::missing;
  std::optional<CaseRecord> stored;
};
std::vector<CaseRow> case_rows(const StudyKind& kind, const CaseStore& store);
// The planned cases to run (missing, running, stale; failed with retry_failed), in the order
// the workers take them: longest first by the wall time that an earlier run of the same case
// took (a stale row: the code or the inputs changed since, the cost mostly did not; a failed
// row), a case without one (missing, interrupted) at the median of those known; ties, and a
// store with no known cost, in plan order. Whole cases are handed out, so the longest cases
// last would keep the other workers idle at the end (benchmarks/README "Scaling with
// workers"); the order changes only which worker runs a case and when, never a result.
std::vector<PlannedCase> pending_cases(const StudyKind& kind, const CaseStore& store, bool retry_failed);
// The index of `key` in `plan`; std::out_of_range when it is not planned.
std::size_t plan_index(const std::vector<PlannedCase>& plan, const std::string& key);
// For a kind that keeps each case's result as text in column `result` of `table` (keyed by
// `key`): the texts of the planned cases stored done or failed with the planned hash, in
// plan order; `missing` gets the keys of the others.
std::vector<std::string> stored_results(const StudyKind& kind, const CaseStore& store, const std::string& table,
                                        std::vector<std::string>& missing);

struct StudyRunOptions {
  int jobs = 1;               // threads, >= 1
  bool retry_failed = false;  // run failed cases again
  bool IsValid(std::string* error) const;
};

struct StudyRunSummary {
  int planned = 0, reused = 0, computed = 0, failed = 0;  // failed: among all planned, at the end
  double wall_seconds = 0.0;
};

// After each finished case, and (note set) for each line of detail a running case reports.
struct StudyProgress {
  int done = 0, total = 0, failures = 0;
  int reused = 0;  // cases taken from the store (done at the start)
  double elapsed = 0.0;
  const std::string* note = nullptr;
};

// The record that marks `c` running on `worker`, and the one of its outcome.
CaseRecord started_record(const StudyKind& kind, const PlannedCase& c, const std::string& worker);
CaseRecord finished_record(const StudyKind& kind, const PlannedCase& c, const CaseOutcome& outcome,
                           const std::string& worker);
// Marks `c` running in the store (kind.start_rows in the same transaction).
void mark_case_running(const StudyKind& kind, CaseStore& store, const PlannedCase& c, const std::string& worker);
// Commits an outcome (kind.write_rows in the same transaction).
void commit_case(const StudyKind& kind, CaseStore& store, const PlannedCase& c, const CaseOutcome& outcome,
                 const std::string& worker);
// kind.run_case, with an exception turned into a failed outcome with its text and the wall time set.
CaseOutcome run_guarded_case(const StudyKind& kind, const PlannedCase& c, const CaseContext& context);
// Makes the store ready for the kind: claims it (a store of another kind is refused), its
// tables, and the study's name and file in meta.
void open_study(const StudyKind& kind, CaseStore& store);

// An outcome as one text (base/field_text.h), with its case's key and worker: what an MPI
// worker sends to the writer. decode throws std::invalid_argument on malformed text.
std::string encode_outcome(const std::string& key, const std::string& worker, const CaseOutcome& outcome);
struct SentOutcome {
  std::string key, worker;
  CaseOutcome outcome;
};
SentOutcome decode_outcome(const std::string& text);

// Runs what the store lacks. std::invalid_argument for invalid options; a StoreError (a
// full disk) is thrown after every worker has stopped, with every case committed before it kept.
StudyRunSummary run_study(StudyKind& kind, CaseStore& store, const StudyRunOptions& o,
                          const std::function<void(const StudyProgress&)>& progress = {});

}  // namespace railquake
