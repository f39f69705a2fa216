// A study kind (studies.md "The study engine"): what the engine (study_engine.h) needs to
// plan a study's cases, run each once, keep its result in the store, and what the report
// reads back. The engine knows no kind: fragility (fragility_engine.h), shake_table
// (shake_table_kind.h), line_response (line_response_kind.h) and a toy kind of the tests
// all come through this interface. A new kind: copy shake_table_kind.{h,cpp}.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "railquake/study/case_store.h"

namespace railquake {

// One planned case: its key in the store, and the hash of everything its result depends on
// (the code's identity included); a stored case is reused only when its hash is the planned one.
struct PlannedCase {
  std::string key;
  std::string input_hash;  // 16 hex digits (base/hash.h)
};

// A finished case as a worker returns it: its status and reason, and its result as the
// kind's own self-delimiting text (exact doubles), which the kind writes into its tables and
// which an MPI worker sends to the writer as it is.
struct CaseOutcome {
  CaseStatus status = CaseStatus::done;  // done or failed
  std::string reason;                    // why failed
  std::string payload;
  double wall_seconds = 0.0;
};

// What a running case may use: the worker's name and a line of detail for --verbose.
struct CaseContext {
  std::string worker;                            // "thread 2", "rank 3 host"
  std::function<void(const std::string&)> note;  // may be empty
};

class StudyKind {
 public:
  virtual ~StudyKind() = default;

  virtual std::string kind() const = 0;  // the study file's `study:` value
  virtual std::string name() const = 0;  // the study's name
  virtual std::string file() const = 0;  // the study file as opened

  // Every case, in the order the workers take them (and the report lists them).
  virtual std::vector<PlannedCase> plan() const = 0;

  // The kind's tables (CREATE TABLE IF NOT EXISTS), made before the first case is stored.
  virtual void create_tables(CaseStore& store) const = 0;
  // Inside the store's transaction that marks `c` running: remove the key's old rows (and
  // write what is known before it runs, if anything).
  virtual void start_rows(CaseStore& store, const PlannedCase& c) const = 0;
  // Inside the store's transaction that commits `c`: replace the key's rows by the outcome's.
  // Called only for an outcome with a payload: a case that threw has none, and the engine
  // then clears the key's rows with start_rows instead (its shared row says why it failed).
  virtual void write_rows(CaseStore& store, const PlannedCase& c, const CaseOutcome& outcome) const = 0;

  // Once, before the pending cases run, on the process that holds the store (what several
  // cases share, e.g. the fragility study's motions and their measures). Default: nothing.
  virtual void prepare(CaseStore& store, const std::vector<PlannedCase>& pending);
  // Runs one case; called from several threads (and processes) at once. A case that fails
  // returns status failed with its reason; it throws only for what is not the case's fault
  // (memory), and the engine then fails it with the exception's text.
  virtual CaseOutcome run_case(const PlannedCase& c, const CaseContext& context) const = 0;
};

}  // namespace railquake
