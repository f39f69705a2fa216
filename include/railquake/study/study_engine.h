// The study engine (studies.md "The study engine"): plans a fragility study's cases, runs
// the ones its store does not hold yet on a thread pool, commits each case to the store as
// soon as it is finished, and composes the fragility results from the store.
//
// Cases: every (variant, motion, sub case), ordered by variant, motion, sub case; the
// threads take the next case in that order as they come free. A case's result depends only
// on its inputs, never on the thread that ran it nor on the others, so the store and the
// composition are the same for any number of threads (and of MPI ranks: src/cli/
// study_mpi.cpp drives the same run_case and commits from one writer).
//
// Resume: a case whose stored row is done (or failed, unless retry_failed) with the planned
// input hash is reused; a row that is running (the study was killed while it ran), stale
// (another hash: the model, motion or code changed) or missing is run. The composition reads
// only rows whose hash is the planned one.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "railquake/seismic/ground_motion.h"
#include "railquake/study/fragility_study.h"
#include "railquake/study/study_store.h"

namespace railquake {

struct StudyCase {
  std::size_t variant = 0, motion = 0;  // into effective_variants() and motions
  int sub_case = 0;
  std::string key;         // case_key(variant name, motion name, sub case)
  std::string input_hash;  // hash_hex of the code identity and the case's input text
};

std::vector<StudyCase> plan_study(const FragilityStudy& st);
// The hash stored with a motion's intensity measures and dominance time.
std::string motion_hash(const FragilityStudy& st, std::size_t motion);

// What the store holds for each planned case.
enum class CaseState { missing = 0, running = 1, stale = 2, done = 3, failed = 4 };
const char* to_string(CaseState s);
struct CaseStatusRow {
  StudyCase planned;
  CaseState state = CaseState::missing;
  std::optional<StoredCase> stored;  // the row (no units or runs), when present
};
std::vector<CaseStatusRow> study_status(const FragilityStudy& st, const StudyStore& store);

// One motion, loaded (records read, targets synthesised) and measured.
struct LoadedMotion {
  GroundMotion ground;
  StoredMotion info;
};
LoadedMotion load_study_motion(const FragilityStudy& st, std::size_t motion);

// Runs one case (the PGA_L search of its sub case) and returns it finished: status done, or
// failed with the reason (a run that failed, or what the search threw; never thrown on).
StoredCase run_case(const FragilityStudy& st, const StudyCase& c, const LoadedMotion& m, const std::string& worker,
                    const std::function<void(const SearchRun&)>& on_run = {});

// The row that marks case `c` running on `worker` (StudyStore::mark_running).
StoredCase started_case(const FragilityStudy& st, const StudyCase& c, const std::string& worker);

struct StudyRunOptions {
  int jobs = 1;               // threads, >= 1
  bool retry_failed = false;  // run failed cases again
  bool IsValid(std::string* error) const;
};

struct StudyRunSummary {
  int planned = 0, reused = 0, computed = 0, failed = 0;  // failed: among all planned, at the end
  double wall_seconds = 0.0;
};

// Runs what the store lacks; `progress` as run_fragility_study's (after each case, and
// after each coupled run with `run` set). std::invalid_argument for an invalid study.
StudyRunSummary run_study(const FragilityStudy& st, StudyStore& store, const StudyRunOptions& o,
                          const std::function<void(const FragilityProgress&)>& progress = {});

// The planned cases to run (missing, running, stale; failed with retry_failed).
std::vector<StudyCase> pending_cases(const FragilityStudy& st, const StudyStore& store, bool retry_failed);

// The results per (variant, motion), composed and fitted from the store's rows with the
// planned hashes (compose_fragility). `missing` lists the planned cases without such a
// row: their units are absent from the composition.
struct ComposedStudy {
  std::vector<FragilityMotionResult> results;
  std::vector<std::string> missing;
};
ComposedStudy compose_study(const FragilityStudy& st, const StudyStore& store);

// A cost estimate before running (railquake study plan): runs per case (bracketing:
// min(levels, 1 + 2.5 log2(levels)), 11.3 measured per case on the model line at 15 levels;
// stepwise: levels, an upper bound) times the seconds per run: the store's measured mean
// per run when it holds finished runs, else 1.2 s of one core (Release, 2-core machine of
// the README; measured on the fragility study after issue 8: 4218 s of case time on 2
// threads for 724 runs of 5 s) per simulated second of an 8-car train, in proportion to
// the cars.
struct StudyEstimate {
  int cases = 0, pending = 0;
  double runs_per_case = 0.0;
  double seconds_per_run = 0.0;
  bool measured = false;  // seconds_per_run from the store
  double core_seconds = 0.0;  // of the pending cases
};
StudyEstimate estimate_study(const FragilityStudy& st, const StudyStore* store);

}  // namespace railquake
