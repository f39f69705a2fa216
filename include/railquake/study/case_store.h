// The store of a study, whatever its kind (studies.md "The study engine"): one SQLite file
// per study, in WAL mode, that holds every case's result as soon as the case is finished, so
// that a study killed at any moment and run again loses no finished case. The store owns
//   meta(key, value)     the store's format, the study's kind, name and file, the last run
//   cases(key, kind, input_hash, code_version, status, reason, wall_s, started_at,
//         finished_at, worker)                         one row per case, of every kind
// and each study kind adds its own tables (study_kind.h create_tables; e.g. the fragility
// kind's fragility_cases, units, runs and motions, fragility_store.h), written in the same
// transaction as the case's row: a kill leaves either the whole case or none of it.
// status: 'running' (started, not finished: a killed study left it), 'done', or 'failed'.
//
// Doubles are stored as SQLite REAL (IEEE binary64, exact); NULL stands for infinity.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "railquake/base/field_text.h"
#include "railquake/base/hash.h"  // railquake_code_identity: recorded in each case and part of its hash

struct sqlite3;
struct sqlite3_stmt;

namespace railquake {

enum class CaseStatus { running = 0, done = 1, failed = 2 };
const char* to_string(CaseStatus s);
// The status of its text in the store ('done', 'failed'; anything else is running).
CaseStatus case_status_from(const std::string& text);

// Errors of the store (cannot open, not a railquake store, SQL failure) with the file name.
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The current time, UTC, ISO 8601 (started_at, finished_at).
std::string utc_now();

// The store's row of one case.
struct CaseRecord {
  std::string key, kind;
  std::string input_hash;    // 16 hex digits
  std::string code_version;  // railquake_code_identity() of the code that ran it
  CaseStatus status = CaseStatus::running;
  std::string reason;        // why failed
  double wall_seconds = 0.0;
  std::string started_at, finished_at;  // UTC, ISO 8601
  std::string worker;        // "thread 2", "rank 3 host"
};

class CaseStore {
 public:
  // Opens or creates the store at `path` (":memory:" for one in memory), WAL mode, full
  // synchronous commits, a 60 s busy timeout. StoreError when it cannot, and, before the
  // file is touched, when it is an SQLite file of something else (it is never converted),
  // or a store of an older format (its cases' hashes name an older code: all stale).
  // Mode::run also takes the exclusive run lock "<path>.lock" (flock, released by the
  // kernel when the process ends, even by SIGKILL): a second `study run` on the same store
  // fails at once with a message naming the process that holds it.
  enum class Mode {
    read_write,  // creates the file and the tables where absent
    read_only,   // an existing store only: nothing is created, converted or written
    run,         // read_write, and the exclusive run lock held for the object's life
  };
  explicit CaseStore(const std::string& path, Mode mode = Mode::read_write);
  virtual ~CaseStore();
  CaseStore(const CaseStore&) = delete;
  CaseStore& operator=(const CaseStore&) = delete;

  const std::string& path() const { return path_; }
  bool read_only() const { return read_only_; }
  void set_meta(const std::string& key, const std::string& value);
  std::optional<std::string> meta(const std::string& key) const;
  // The study kind this store holds (meta 'kind'): set on the first run, and a study of
  // another kind is refused (StoreError naming both) rather than mixed in.
  void claim_kind(const std::string& kind);

  // Runs SQL (no results); StoreError on failure.
  void exec(const std::string& sql) const;
  // f() inside BEGIN IMMEDIATE ... COMMIT; rolled back when it throws.
  void transaction(const std::function<void()>& f);

  std::optional<CaseRecord> record(const std::string& key) const;
  std::vector<CaseRecord> records() const;  // ordered by key
  // Marks a case running, committed: `clear_rows` (the kind's) deletes the key's own rows,
  // in the transaction that replaces the case's row.
  void mark_running(const CaseRecord& c, const std::function<void()>& clear_rows = {});
  // Writes a finished case (done or failed): `replace_rows` (the kind's) deletes and writes
  // the key's own rows, in the transaction that replaces the case's row. started_at, when
  // empty, is the running row's; finished_at, when empty, now.
  void commit(const CaseRecord& c, const std::function<void()>& replace_rows = {});

  // meta and cases as text, rows ordered by key; with_timings false leaves out wall_s,
  // started_at, finished_at, worker and the meta keys last_run_* (what may differ between
  // runs of the same study).
  std::string dump_cases(bool with_timings) const;

  sqlite3* db() const { return db_; }

 private:
  void take_run_lock();
  void close_all();  // the connection and the run lock, each once
  void insert_record(const CaseRecord& c);
  sqlite3* db_ = nullptr;
  std::string path_;
  int lock_fd_ = -1;
  bool read_only_ = false;
};

// One prepared statement on a store; binds by position from 1, steps, reads columns from 0.
// A double that is infinite binds as NULL, and NULL reads back as `if_null`.
class StoreStatement {
 public:
  StoreStatement(const CaseStore& store, const std::string& sql);
  ~StoreStatement();
  StoreStatement(const StoreStatement&) = delete;
  StoreStatement& operator=(const StoreStatement&) = delete;
  StoreStatement& bind(int i, const std::string& v);
  StoreStatement& bind(int i, const char* v) { return bind(i, std::string(v)); }
  StoreStatement& bind(int i, double v);
  StoreStatement& bind(int i, long long v);
  StoreStatement& bind(int i, int v) { return bind(i, static_cast<long long>(v)); }
  StoreStatement& bind(int i, bool v) { return bind(i, v ? 1LL : 0LL); }
  bool step();  // true while there is a row
  void run();   // steps to the end, then resets for the next bindings
  std::string text(int c) const;
  double real(int c, double if_null) const;
  long long integer(int c) const;

 private:
  [[noreturn]] void fail(const char* what) const;
  sqlite3* db_;
  std::string path_;
  sqlite3_stmt* st_ = nullptr;
};

}  // namespace railquake
