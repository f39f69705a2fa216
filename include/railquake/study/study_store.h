// The store of a study (studies.md "The study engine"): one SQLite file per study, in WAL
// mode, that holds every case's result as soon as the case is finished, so that a study
// killed at any moment and run again loses no finished case.
//
// A case is one (variant, motion, sub case) of a fragility study: the PGA_L search of the
// sub case's evaluation units (study/pga_limit.h). Tables (plain SQL: query them with the
// sqlite3 shell):
//   meta(key, value)                      the study's name, file and the code that made it
//   motions(name, input_hash, pga, pgv, dominance_time)   the base motions (m/s^2, m/s, s)
//   cases(key, variant, motion, sub_case, input_hash, code_version, seed, status, reason,
//         units, derailed_units, deviated_units, failed_units, runs, dofs,
//         wall_s, started_at, finished_at, worker)
//   units(case_key, unit, x_centre, pga_derailment, pga_deviation, safe_derailment, mode,
//         max_surface_force, failed)      per evaluation unit; NULL limit = none up to pga_max
//   runs(case_key, seq, pga, ok, stopped_early, steps, derailed, deviated, integrator,
//        message, ida_failure, wall_s)    every coupled run of the search, in order
// status: 'running' (started, not finished: a killed study left it), 'done', or 'failed'
// (a run it needed failed, or the case threw: `reason` says why; units that did not need
// the failed run keep their limits). A case's rows are written in one transaction: a kill
// leaves either the whole case or none of it.
//
// input_hash: FNV-1a 64 of the code's identity (version and git commit) and the text of
// everything the case depends on (study/fragility_study.h input_text of the study, the
// variant and the motion, the sub case index). A stored case is reused only when its hash
// equals the planned one; a changed model, motion or code makes it stale, and it is run again.
//
// Doubles are stored as SQLite REAL (IEEE binary64, exact): a result composed from the store
// is bit-identical to the one computed.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "railquake/base/hash.h"
#include "railquake/study/pga_limit.h"

struct sqlite3;

namespace railquake {

enum class CaseStatus { running = 0, done = 1, failed = 2 };
const char* to_string(CaseStatus s);

struct StoredCase {
  std::string key;  // "<variant>/<motion>/<sub case>", "<motion>/<sub case>" for the base model
  std::string variant, motion;
  int sub_case = 0;
  std::string input_hash;    // 16 hex digits
  std::string code_version;  // railquake_code_identity() of the code that ran it
  std::uint64_t seed = 0;    // the motion's synthesis seed (0 for a record)
  CaseStatus status = CaseStatus::running;
  std::string reason;        // why failed
  SubCaseResult result;      // result.sub_case: only its index is stored
  double wall_seconds = 0.0;
  std::string started_at, finished_at;  // UTC, ISO 8601
  std::string worker;        // "thread 2", "rank 3 host"
};

struct StoredMotion {
  std::string name, input_hash;
  double pga = 0.0, pgv = 0.0, dominance_time = 0.0;
};

// Errors of the store (cannot open, not a railquake store, SQL failure) with the file name.
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "railquake <version> (<git describe>)": recorded in each case and part of its hash.
std::string railquake_code_identity();
std::string case_key(const std::string& variant, const std::string& motion, int sub_case);

class StudyStore {
 public:
  // Opens or creates the store at `path` (":memory:" for one in memory), WAL mode, full
  // synchronous commits, a 60 s busy timeout. StoreError when it cannot, and, before the
  // file is touched, when it is an SQLite file of something else (it is never converted).
  // Mode::run also takes the exclusive run lock "<path>.lock" (flock, released by the
  // kernel when the process ends, even by SIGKILL): a second `study run` on the same store
  // fails at once with a message naming the process that holds it.
  enum class Mode {
    read_write,  // creates the file and the tables where absent
    read_only,   // an existing store only: nothing is created, converted or written
    run,         // read_write, and the exclusive run lock held for the object's life
  };
  explicit StudyStore(const std::string& path, Mode mode = Mode::read_write);
  ~StudyStore();
  StudyStore(const StudyStore&) = delete;
  StudyStore& operator=(const StudyStore&) = delete;

  const std::string& path() const { return path_; }
  void set_meta(const std::string& key, const std::string& value);
  std::optional<std::string> meta(const std::string& key) const;

  void put_motion(const StoredMotion& m);
  std::optional<StoredMotion> motion(const std::string& name) const;

  // The case's row and its units and runs; nullopt when absent.
  std::optional<StoredCase> find(const std::string& key) const;
  // Status and hash of every case (no units or runs), ordered by key.
  std::vector<StoredCase> list() const;
  // Marks a case running (replaces whatever was stored under its key), committed.
  void mark_running(const StoredCase& c);
  // Writes the finished case (status done or failed) with its units and runs, in one
  // transaction that replaces the key's earlier rows.
  void commit(const StoredCase& c);

  // Every table as text, rows ordered by key; with_timings false leaves out wall_s,
  // started_at, finished_at, worker and the meta keys last_run_* (what may differ between
  // runs of the same study).
  std::string dump(bool with_timings) const;

 private:
  void exec(const std::string& sql) const;
  void take_run_lock();
  void close_all();  // the connection and the run lock, each once
  sqlite3* db_ = nullptr;
  std::string path_;
  int lock_fd_ = -1;
};

// A finished case as one self-delimiting text (exact doubles): what an MPI worker sends to
// the writer. decode throws std::invalid_argument on malformed text.
std::string encode_case(const StoredCase& c);
StoredCase decode_case(const std::string& text);

}  // namespace railquake
