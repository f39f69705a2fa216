#include "railquake/study/case_store.h"

#include <sqlite3.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <limits>
#include <sstream>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace railquake {

namespace {

// The format of the tables. 1: the fragility study's tables only (before the engine served
// every kind); 2: the generic cases table, each kind's own tables beside it.
constexpr const char* kStoreFormat = "railquake study store 2";
constexpr const char* kOldStoreFormat = "railquake study store 1";

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS cases(key TEXT PRIMARY KEY, kind TEXT NOT NULL, input_hash TEXT NOT NULL,
  code_version TEXT NOT NULL, status TEXT NOT NULL CHECK(status IN ('running', 'done', 'failed')),
  reason TEXT NOT NULL, wall_s REAL, started_at TEXT, finished_at TEXT, worker TEXT);
)sql";

constexpr const char* kRecordColumns =
    "key, kind, input_hash, code_version, status, reason, wall_s, started_at, finished_at, worker";

CaseRecord record_row(const StoreStatement& s) {
  CaseRecord c;
  c.key = s.text(0);
  c.kind = s.text(1);
  c.input_hash = s.text(2);
  c.code_version = s.text(3);
  c.status = case_status_from(s.text(4));
  c.reason = s.text(5);
  c.wall_seconds = s.real(6, 0.0);
  c.started_at = s.text(7);
  c.finished_at = s.text(8);
  c.worker = s.text(9);
  return c;
}

}  // namespace

CaseStatus case_status_from(const std::string& s) {
  if (s == "done") return CaseStatus::done;
  if (s == "failed") return CaseStatus::failed;
  return CaseStatus::running;
}

const char* to_string(CaseStatus s) {
  switch (s) {
    case CaseStatus::running: return "running";
    case CaseStatus::done: return "done";
    case CaseStatus::failed: return "failed";
  }
  return "?";
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// ---- Statements ---------------------------------------------------------------------------

StoreStatement::StoreStatement(const CaseStore& store, const std::string& sql) : db_(store.db()), path_(store.path()) {
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &st_, nullptr) != SQLITE_OK) fail("prepare");
}
StoreStatement::~StoreStatement() { sqlite3_finalize(st_); }
StoreStatement& StoreStatement::bind(int i, const std::string& v) {
  if (sqlite3_bind_text(st_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT) != SQLITE_OK) fail("bind");
  return *this;
}
StoreStatement& StoreStatement::bind(int i, double v) {
  // NULL stands for "no limit" (infinity), which JSON and SQL readers handle poorly.
  if ((std::isinf(v) ? sqlite3_bind_null(st_, i) : sqlite3_bind_double(st_, i, v)) != SQLITE_OK) fail("bind");
  return *this;
}
StoreStatement& StoreStatement::bind(int i, long long v) {
  if (sqlite3_bind_int64(st_, i, v) != SQLITE_OK) fail("bind");
  return *this;
}
bool StoreStatement::step() {
  const int rc = sqlite3_step(st_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  fail("step");
}
void StoreStatement::run() {
  while (step()) {
  }
  sqlite3_reset(st_);
}
std::string StoreStatement::text(int c) const {
  const unsigned char* p = sqlite3_column_text(st_, c);
  return p ? std::string(reinterpret_cast<const char*>(p)) : std::string();
}
double StoreStatement::real(int c, double if_null) const {
  return sqlite3_column_type(st_, c) == SQLITE_NULL ? if_null : sqlite3_column_double(st_, c);
}
long long StoreStatement::integer(int c) const { return sqlite3_column_int64(st_, c); }
void StoreStatement::fail(const char* what) const {
  throw StoreError("study store " + path_ + ": " + what + ": " + sqlite3_errmsg(db_));
}

// ---- The store ----------------------------------------------------------------------------

CaseStore::CaseStore(const std::string& path, Mode mode) : path_(path), read_only_(mode == Mode::read_only) {
  if (mode == Mode::run) take_run_lock();
  const int flags = (read_only_ ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE) | SQLITE_OPEN_FULLMUTEX;
  if (read_only_ && path != ":memory:" && !std::filesystem::exists(path)) {
    close_all();
    throw StoreError("study store " + path + ": no such file");
  }
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    close_all();
    throw StoreError("study store " + path + ": cannot open: " + why);
  }
  sqlite3_busy_timeout(db_, 60000);
  try {
    // What the file holds, read before anything is written: an SQLite file of another
    // program (tables, no railquake meta) is refused untouched, neither given our tables
    // nor switched to WAL.
    bool has_meta = false;
    int tables = 0;
    {
      StoreStatement q(*this, "SELECT name FROM sqlite_master WHERE type = 'table'");
      while (q.step()) {
        ++tables;
        if (q.text(0) == "meta") has_meta = true;
      }
    }
    std::optional<std::string> format;
    if (has_meta) format = meta("store");
    if (tables > 0 && !format) {
      throw StoreError("study store " + path + ": an SQLite file that is not a railquake study store (it has " +
                       std::to_string(tables) + " table(s) and no railquake 'store' entry); it was not changed");
    }
    if (format && *format == kOldStoreFormat) {
      throw StoreError("study store " + path + ": written by an older railquake (format 1); its cases hold that "
                       "code's hash and would all be run again: remove it, or choose another --out");
    }
    if (format && *format != kStoreFormat) {
      throw StoreError("study store " + path + ": not a railquake study store (meta 'store' is '" + *format + "')");
    }
    if (read_only_) {
      if (!format) throw StoreError("study store " + path + ": an empty file, not a railquake study store");
      return;
    }
    exec("PRAGMA journal_mode=WAL;");
    exec("PRAGMA synchronous=FULL;");
    exec(kSchema);
    if (!format) set_meta("store", kStoreFormat);
  } catch (const StoreError&) {
    close_all();  // a constructor that throws runs no destructor
    throw;
  }
}

void CaseStore::take_run_lock() {
  if (path_ == ":memory:") return;
  const std::string lock_path = path_ + ".lock";
  lock_fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw StoreError("study store " + path_ + ": cannot open the run lock " + lock_path + ": " + std::strerror(errno));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    char holder[64] = {0};
    const ssize_t got = ::pread(lock_fd_, holder, sizeof holder - 1, 0);
    std::string who = got > 0 ? std::string(holder, static_cast<std::size_t>(got)) : std::string();
    while (!who.empty() && (who.back() == '\n' || who.back() == ' ')) who.pop_back();
    ::close(lock_fd_);
    lock_fd_ = -1;
    if (e == EWOULDBLOCK) {
      throw StoreError("study store " + path_ + ": another railquake process is running this study" +
                       (who.empty() ? std::string() : " (" + who + ")") + "; wait for it, or stop it, and run again");
    }
    throw StoreError("study store " + path_ + ": cannot take the run lock " + lock_path + ": " + std::strerror(e));
  }
  const std::string me = "pid " + std::to_string(::getpid()) + "\n";
  if (::ftruncate(lock_fd_, 0) != 0 || ::pwrite(lock_fd_, me.data(), me.size(), 0) < 0) {
    // The lock is held all the same; only the message for a second process is poorer.
  }
}

void CaseStore::close_all() {
  sqlite3_close(db_);
  db_ = nullptr;
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the run lock
  lock_fd_ = -1;
}

CaseStore::~CaseStore() { close_all(); }

void CaseStore::exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string why = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    throw StoreError("study store " + path_ + ": " + why);
  }
}

void CaseStore::transaction(const std::function<void()>& f) {
  exec("BEGIN IMMEDIATE;");
  try {
    f();
    exec("COMMIT;");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK;", nullptr, nullptr, nullptr);
    throw;
  }
}

void CaseStore::set_meta(const std::string& key, const std::string& value) {
  StoreStatement(*this, "INSERT OR REPLACE INTO meta(key, value) VALUES(?, ?)").bind(1, key).bind(2, value).run();
}

std::optional<std::string> CaseStore::meta(const std::string& key) const {
  StoreStatement s(*this, "SELECT value FROM meta WHERE key = ?");
  s.bind(1, key);
  if (!s.step()) return std::nullopt;
  return s.text(0);
}

void CaseStore::claim_kind(const std::string& kind) {
  const auto held = meta("kind");
  if (held && *held != kind) {
    throw StoreError("study store " + path_ + ": holds a " + *held + " study, not a " + kind +
                     " study: choose another --out");
  }
  if (!held && !read_only_) set_meta("kind", kind);
}

std::optional<CaseRecord> CaseStore::record(const std::string& key) const {
  StoreStatement s(*this, std::string("SELECT ") + kRecordColumns + " FROM cases WHERE key = ?");
  s.bind(1, key);
  if (!s.step()) return std::nullopt;
  return record_row(s);
}

std::vector<CaseRecord> CaseStore::records() const {
  StoreStatement s(*this, std::string("SELECT ") + kRecordColumns + " FROM cases ORDER BY key");
  std::vector<CaseRecord> out;
  while (s.step()) out.push_back(record_row(s));
  return out;
}

void CaseStore::insert_record(const CaseRecord& c) {
  StoreStatement(*this, "INSERT OR REPLACE INTO cases(key, kind, input_hash, code_version, status, reason, wall_s, "
                        "started_at, finished_at, worker) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?)")
      .bind(1, c.key).bind(2, c.kind).bind(3, c.input_hash).bind(4, c.code_version).bind(5, to_string(c.status))
      .bind(6, c.reason).bind(7, c.wall_seconds).bind(8, c.started_at).bind(9, c.finished_at).bind(10, c.worker).run();
}

void CaseStore::mark_running(const CaseRecord& c, const std::function<void()>& clear_rows) {
  transaction([&] {
    if (clear_rows) clear_rows();
    CaseRecord r = c;
    r.status = CaseStatus::running;
    if (r.started_at.empty()) r.started_at = utc_now();
    insert_record(r);
  });
}

void CaseStore::commit(const CaseRecord& c, const std::function<void()>& replace_rows) {
  if (c.status == CaseStatus::running) throw std::invalid_argument("commit: a case must be done or failed");
  transaction([&] {
    CaseRecord r = c;
    if (r.started_at.empty()) {
      // The running row's start time (mark_running), which a worker's copy of the case
      // does not carry: the thread and MPI workers build their result apart from it.
      StoreStatement q(*this, "SELECT started_at FROM cases WHERE key = ?");
      q.bind(1, c.key);
      if (q.step()) r.started_at = q.text(0);
    }
    if (r.finished_at.empty()) r.finished_at = utc_now();
    if (replace_rows) replace_rows();
    insert_record(r);
  });
}

std::string CaseStore::dump_cases(bool with_timings) const {
  std::ostringstream o;
  o << "meta\n";
  {
    StoreStatement s(*this, "SELECT key, value FROM meta ORDER BY key");
    while (s.step())
      if (with_timings || s.text(0).rfind("last_run", 0) != 0) o << "  " << s.text(0) << " = " << s.text(1) << "\n";
  }
  o << "cases\n";
  {
    StoreStatement s(*this, std::string("SELECT ") + kRecordColumns + " FROM cases ORDER BY key");
    while (s.step()) {
      o << "  " << s.text(0) << " | " << s.text(1) << " | " << s.text(2) << " | " << s.text(3) << " | " << s.text(4)
        << " | " << s.text(5);
      if (with_timings)
        o << " | " << exact_text(s.real(6, 0.0)) << " | " << s.text(7) << " | " << s.text(8) << " | " << s.text(9);
      o << "\n";
    }
  }
  return o.str();
}

}  // namespace railquake
