// The fragility study as a study kind (study_kind.h) of the engine (study_engine.h): its
// cases, their hashes, running one (the PGA_L search of its sub case), its rows in the store
// (fragility_store.h), and the fragility results composed from the store.
//
// Cases: every (variant, motion, sub case), ordered by variant, motion, sub case; the
// threads take the next case in that order as they come free. The composition reads only
// rows whose hash is the planned one.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "railquake/seismic/ground_motion.h"
#include "railquake/study/fragility_store.h"
#include "railquake/study/fragility_study.h"
#include "railquake/study/study_engine.h"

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
struct CaseStatusRow {
  StudyCase planned;
  CaseState state = CaseState::missing;
  std::optional<StoredCase> stored;  // the row (no units or runs), when present
};
std::vector<CaseStatusRow> study_status(const FragilityStudy& st, const CaseStore& store);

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

// The kind: a study file's `study: fragility`. Motions are loaded once each, when a case
// first needs them (prepare loads those of the pending cases and stores their measures).
class FragilityKind final : public StudyKind {
 public:
  explicit FragilityKind(FragilityStudy study);
  const FragilityStudy& study() const { return study_; }

  std::string kind() const override { return "fragility"; }
  std::string name() const override { return study_.name; }
  std::string file() const override { return study_.file; }
  std::vector<PlannedCase> plan() const override;
  void create_tables(CaseStore& store) const override;
  void start_rows(CaseStore& store, const PlannedCase& c) const override;
  void write_rows(CaseStore& store, const PlannedCase& c, const CaseOutcome& outcome) const override;
  void prepare(CaseStore& store, const std::vector<PlannedCase>& pending) override;
  CaseOutcome run_case(const PlannedCase& c, const CaseContext& context) const override;

  // The planned case of a key (std::out_of_range for a key not planned).
  const StudyCase& planned(const std::string& key) const;

 private:
  const LoadedMotion& motion(std::size_t m) const;
  FragilityStudy study_;
  std::vector<StudyCase> plan_;
  std::map<std::string, std::size_t> index_;
  mutable std::mutex motions_lock_;
  mutable std::map<std::size_t, std::shared_ptr<const LoadedMotion>> motions_;
};

// Runs what the store lacks (run_study of the engine with the fragility kind).
// std::invalid_argument for an invalid study.
StudyRunSummary run_study(const FragilityStudy& st, CaseStore& store, const StudyRunOptions& o,
                          const std::function<void(const StudyProgress&)>& progress = {});

// Runs every (variant, motion, sub case) on `jobs` threads in a store in memory; results do
// not depend on `jobs`.
std::vector<FragilityMotionResult> run_fragility_study(const FragilityStudy& study, int jobs,
                                                       const std::function<void(const StudyProgress&)>& progress = {});

// The planned cases to run (missing, running, stale; failed with retry_failed).
std::vector<StudyCase> pending_cases(const FragilityStudy& st, const CaseStore& store, bool retry_failed);

// The results per (variant, motion), composed and fitted from the store's rows with the
// planned hashes (compose_fragility). `missing` lists the planned cases without such a
// row: their units are absent from the composition.
struct ComposedStudy {
  std::vector<FragilityMotionResult> results;
  std::vector<std::string> missing;
};
ComposedStudy compose_study(const FragilityStudy& st, const CaseStore& store);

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
StudyEstimate estimate_study(const FragilityStudy& st, const CaseStore* store);

}  // namespace railquake
