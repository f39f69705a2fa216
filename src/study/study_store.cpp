#include "railquake/study/study_store.h"

#include <sqlite3.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <optional>
#include <sstream>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "railquake/git_info.h"
#include "railquake/version.h"

namespace railquake {

const char* to_string(CaseStatus s) {
  switch (s) {
    case CaseStatus::running: return "running";
    case CaseStatus::done: return "done";
    case CaseStatus::failed: return "failed";
  }
  return "?";
}

namespace {

CaseStatus status_from(const std::string& s) {
  if (s == "done") return CaseStatus::done;
  if (s == "failed") return CaseStatus::failed;
  return CaseStatus::running;
}

DerailmentMode mode_from(const std::string& s) {
  // Every mode of the enum, none .. overturning (a store written after issue 15 holds all).
  for (int k = 0; k <= static_cast<int>(DerailmentMode::overturning); ++k)
    if (s == to_string(static_cast<DerailmentMode>(k))) return static_cast<DerailmentMode>(k);
  throw std::invalid_argument("unknown derailment mode '" + s + "'");
}

// One prepared statement; binds by position from 1, steps, reads columns from 0.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& path, const char* sql) : db_(db), path_(path) {
    if (sqlite3_prepare_v2(db, sql, -1, &st_, nullptr) != SQLITE_OK) fail("prepare");
  }
  ~Statement() { sqlite3_finalize(st_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement& bind(int i, const std::string& v) {
    check(sqlite3_bind_text(st_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Statement& bind(int i, const char* v) { return bind(i, std::string(v)); }
  Statement& bind(int i, double v) {
    // NULL stands for "no limit" (infinity), which JSON and SQL readers handle poorly.
    check(std::isinf(v) ? sqlite3_bind_null(st_, i) : sqlite3_bind_double(st_, i, v));
    return *this;
  }
  Statement& bind(int i, long long v) {
    check(sqlite3_bind_int64(st_, i, v));
    return *this;
  }
  Statement& bind(int i, int v) { return bind(i, static_cast<long long>(v)); }
  Statement& bind(int i, bool v) { return bind(i, v ? 1LL : 0LL); }
  // true while there is a row.
  bool step() {
    const int rc = sqlite3_step(st_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail("step");
  }
  void run() {
    while (step()) {
    }
    sqlite3_reset(st_);
  }
  std::string text(int c) const {
    const unsigned char* p = sqlite3_column_text(st_, c);
    return p ? std::string(reinterpret_cast<const char*>(p)) : std::string();
  }
  double real(int c, double if_null = kNoLimit) const {
    return sqlite3_column_type(st_, c) == SQLITE_NULL ? if_null : sqlite3_column_double(st_, c);
  }
  long long integer(int c) const { return sqlite3_column_int64(st_, c); }

 private:
  void check(int rc) {
    if (rc != SQLITE_OK) fail("bind");
  }
  [[noreturn]] void fail(const char* what) {
    throw StoreError("study store " + path_ + ": " + what + ": " + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  std::string path_;
  sqlite3_stmt* st_ = nullptr;
};

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string exact(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS motions(name TEXT PRIMARY KEY, input_hash TEXT NOT NULL, pga REAL NOT NULL,
  pgv REAL NOT NULL, dominance_time REAL NOT NULL);
CREATE TABLE IF NOT EXISTS cases(key TEXT PRIMARY KEY, variant TEXT NOT NULL, motion TEXT NOT NULL,
  sub_case INTEGER NOT NULL, input_hash TEXT NOT NULL, code_version TEXT NOT NULL, seed INTEGER NOT NULL,
  status TEXT NOT NULL CHECK(status IN ('running', 'done', 'failed')), reason TEXT NOT NULL,
  units INTEGER, derailed_units INTEGER, deviated_units INTEGER, failed_units INTEGER, runs INTEGER,
  dofs INTEGER, wall_s REAL, started_at TEXT, finished_at TEXT, worker TEXT);
CREATE TABLE IF NOT EXISTS units(case_key TEXT NOT NULL, unit INTEGER NOT NULL, x_centre REAL NOT NULL,
  pga_derailment REAL, pga_deviation REAL, safe_derailment REAL NOT NULL, mode TEXT NOT NULL,
  max_surface_force REAL NOT NULL, failed INTEGER NOT NULL, PRIMARY KEY(case_key, unit));
CREATE TABLE IF NOT EXISTS runs(case_key TEXT NOT NULL, seq INTEGER NOT NULL, pga REAL NOT NULL,
  ok INTEGER NOT NULL, stopped_early INTEGER NOT NULL, steps INTEGER NOT NULL, derailed INTEGER NOT NULL,
  deviated INTEGER NOT NULL, integrator TEXT NOT NULL, message TEXT NOT NULL, ida_failure TEXT NOT NULL,
  wall_s REAL NOT NULL, PRIMARY KEY(case_key, seq));
)sql";

}  // namespace

std::string railquake_code_identity() {
  return std::string("railquake ") + kVersion + " (" + kGitDescribe + ")";
}

std::string case_key(const std::string& variant, const std::string& motion, int sub_case) {
  return (variant.empty() ? std::string() : variant + "/") + motion + "/" + std::to_string(sub_case);
}

StudyStore::StudyStore(const std::string& path, Mode mode) : path_(path) {
  if (mode == Mode::run) take_run_lock();
  const bool read_only = mode == Mode::read_only;
  const int flags = (read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE) | SQLITE_OPEN_FULLMUTEX;
  if (read_only && path != ":memory:" && !std::filesystem::exists(path)) {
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
      Statement q(db_, path_, "SELECT name FROM sqlite_master WHERE type = 'table'");
      while (q.step()) {
        ++tables;
        if (q.text(0) == "meta") has_meta = true;
      }
    }
    std::optional<std::string> kind;
    if (has_meta) kind = meta("store");
    if (tables > 0 && !kind) {
      throw StoreError("study store " + path + ": an SQLite file that is not a railquake study store (it has " +
                       std::to_string(tables) + " table(s) and no railquake 'store' entry); it was not changed");
    }
    if (kind && *kind != "railquake study store 1") {
      throw StoreError("study store " + path + ": not a railquake study store (meta 'store' is '" + *kind + "')");
    }
    if (read_only) {
      if (!kind) throw StoreError("study store " + path + ": an empty file, not a railquake study store");
      return;
    }
    exec("PRAGMA journal_mode=WAL;");
    exec("PRAGMA synchronous=FULL;");
    exec(kSchema);
    if (!kind) set_meta("store", "railquake study store 1");
  } catch (const StoreError& e) {
    close_all();  // a constructor that throws runs no destructor
    // "file is not a database" and the like, with the file's name.
    throw;
  }
}

void StudyStore::take_run_lock() {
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

void StudyStore::close_all() {
  sqlite3_close(db_);
  db_ = nullptr;
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the run lock
  lock_fd_ = -1;
}

StudyStore::~StudyStore() { close_all(); }

void StudyStore::exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string why = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    throw StoreError("study store " + path_ + ": " + why);
  }
}

void StudyStore::set_meta(const std::string& key, const std::string& value) {
  Statement(db_, path_, "INSERT OR REPLACE INTO meta(key, value) VALUES(?, ?)").bind(1, key).bind(2, value).run();
}

std::optional<std::string> StudyStore::meta(const std::string& key) const {
  Statement s(db_, path_, "SELECT value FROM meta WHERE key = ?");
  s.bind(1, key);
  if (!s.step()) return std::nullopt;
  return s.text(0);
}

void StudyStore::put_motion(const StoredMotion& m) {
  Statement(db_, path_, "INSERT OR REPLACE INTO motions(name, input_hash, pga, pgv, dominance_time) VALUES(?, ?, ?, ?, ?)")
      .bind(1, m.name).bind(2, m.input_hash).bind(3, m.pga).bind(4, m.pgv).bind(5, m.dominance_time).run();
}

std::optional<StoredMotion> StudyStore::motion(const std::string& name) const {
  Statement s(db_, path_, "SELECT name, input_hash, pga, pgv, dominance_time FROM motions WHERE name = ?");
  s.bind(1, name);
  if (!s.step()) return std::nullopt;
  return StoredMotion{s.text(0), s.text(1), s.real(2), s.real(3), s.real(4)};
}

namespace {

constexpr const char* kCaseColumns =
    "key, variant, motion, sub_case, input_hash, code_version, seed, status, reason, dofs, wall_s, started_at, "
    "finished_at, worker";

StoredCase case_row(const Statement& s) {
  StoredCase c;
  c.key = s.text(0);
  c.variant = s.text(1);
  c.motion = s.text(2);
  c.sub_case = static_cast<int>(s.integer(3));
  c.input_hash = s.text(4);
  c.code_version = s.text(5);
  c.seed = static_cast<std::uint64_t>(s.integer(6));
  c.status = status_from(s.text(7));
  c.reason = s.text(8);
  c.result.sub_case.index = c.sub_case;
  c.result.failure = c.status == CaseStatus::failed ? c.reason : "";
  c.result.dofs = static_cast<int>(s.integer(9));
  c.wall_seconds = s.real(10, 0.0);
  c.result.wall_seconds = c.wall_seconds;
  c.started_at = s.text(11);
  c.finished_at = s.text(12);
  c.worker = s.text(13);
  return c;
}

}  // namespace

std::optional<StoredCase> StudyStore::find(const std::string& key) const {
  Statement s(db_, path_, (std::string("SELECT ") + kCaseColumns + " FROM cases WHERE key = ?").c_str());
  s.bind(1, key);
  if (!s.step()) return std::nullopt;
  StoredCase c = case_row(s);
  Statement u(db_, path_,
              "SELECT unit, x_centre, pga_derailment, pga_deviation, safe_derailment, mode, max_surface_force, failed "
              "FROM units WHERE case_key = ? ORDER BY unit");
  u.bind(1, key);
  while (u.step()) {
    UnitLimit l;
    l.unit = static_cast<int>(u.integer(0));
    l.x_centre = u.real(1);
    l.pga_derailment = u.real(2);
    l.pga_deviation = u.real(3);
    l.safe_derailment = u.real(4);
    l.mode = mode_from(u.text(5));
    l.max_surface_force = u.real(6);
    const long long code = u.integer(7);
    if (code < 0 || code > 2) throw StoreError("study store " + path_ + ": unit " + std::to_string(l.unit) + " of case " + key + " has failed = " + std::to_string(code) + " (0, 1 or 2)");
    l.set_failure_code(static_cast<int>(code));
    c.result.units.push_back(l);
  }
  Statement r(db_, path_,
              "SELECT pga, ok, stopped_early, steps, derailed, deviated, integrator, message, ida_failure, wall_s "
              "FROM runs WHERE case_key = ? ORDER BY seq");
  r.bind(1, key);
  while (r.step()) {
    SearchRun run;
    run.pga = r.real(0);
    run.ok = r.integer(1) != 0;
    run.stopped_early = r.integer(2) != 0;
    run.steps = static_cast<long>(r.integer(3));
    run.derailed = static_cast<int>(r.integer(4));
    run.deviated = static_cast<int>(r.integer(5));
    run.integrator = r.text(6);
    run.message = r.text(7);
    run.ida_failure = r.text(8);
    run.wall_seconds = r.real(9);
    c.result.runs.push_back(run);
  }
  return c;
}

std::vector<StoredCase> StudyStore::list() const {
  Statement s(db_, path_, (std::string("SELECT ") + kCaseColumns + " FROM cases ORDER BY key").c_str());
  std::vector<StoredCase> out;
  while (s.step()) out.push_back(case_row(s));
  return out;
}

namespace {

void delete_case(sqlite3* db, const std::string& path, const std::string& key) {
  for (const char* sql : {"DELETE FROM units WHERE case_key = ?", "DELETE FROM runs WHERE case_key = ?",
                          "DELETE FROM cases WHERE key = ?"})
    Statement(db, path, sql).bind(1, key).run();
}

void insert_case_row(sqlite3* db, const std::string& path, const StoredCase& c) {
  int derailed = 0, deviated = 0, failed = 0;
  for (const UnitLimit& u : c.result.units) {
    derailed += std::isfinite(u.pga_derailment) ? 1 : 0;
    deviated += std::isfinite(u.pga_deviation) ? 1 : 0;
    failed += u.failed ? 1 : 0;
  }
  Statement(db, path,
            "INSERT INTO cases(key, variant, motion, sub_case, input_hash, code_version, seed, status, reason, units, "
            "derailed_units, deviated_units, failed_units, runs, dofs, wall_s, started_at, finished_at, worker) "
            "VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)")
      .bind(1, c.key).bind(2, c.variant).bind(3, c.motion).bind(4, c.sub_case).bind(5, c.input_hash)
      .bind(6, c.code_version).bind(7, static_cast<long long>(c.seed)).bind(8, to_string(c.status)).bind(9, c.reason)
      .bind(10, static_cast<int>(c.result.units.size())).bind(11, derailed).bind(12, deviated).bind(13, failed)
      .bind(14, static_cast<int>(c.result.runs.size())).bind(15, c.result.dofs).bind(16, c.wall_seconds)
      .bind(17, c.started_at).bind(18, c.finished_at).bind(19, c.worker).run();
}

}  // namespace

void StudyStore::mark_running(const StoredCase& c) {
  exec("BEGIN IMMEDIATE;");
  try {
    delete_case(db_, path_, c.key);
    StoredCase r = c;
    r.status = CaseStatus::running;
    r.result.units.clear();
    r.result.runs.clear();
    if (r.started_at.empty()) r.started_at = utc_now();
    insert_case_row(db_, path_, r);
    exec("COMMIT;");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK;", nullptr, nullptr, nullptr);
    throw;
  }
}

void StudyStore::commit(const StoredCase& c) {
  if (c.status == CaseStatus::running) throw std::invalid_argument("commit: a case must be done or failed");
  exec("BEGIN IMMEDIATE;");
  try {
    StoredCase r = c;
    if (r.started_at.empty()) {
      // The running row's start time (mark_running), which the engine's copy of the case
      // does not carry: the thread and MPI workers build their result apart from it.
      Statement q(db_, path_, "SELECT started_at FROM cases WHERE key = ?");
      q.bind(1, c.key);
      if (q.step()) r.started_at = q.text(0);
    }
    delete_case(db_, path_, c.key);
    if (r.finished_at.empty()) r.finished_at = utc_now();
    insert_case_row(db_, path_, r);
    Statement u(db_, path_,
                "INSERT INTO units(case_key, unit, x_centre, pga_derailment, pga_deviation, safe_derailment, mode, "
                "max_surface_force, failed) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?)");
    for (const UnitLimit& l : c.result.units) {
      u.bind(1, c.key).bind(2, l.unit).bind(3, l.x_centre).bind(4, l.pga_derailment).bind(5, l.pga_deviation)
          .bind(6, l.safe_derailment).bind(7, to_string(l.mode)).bind(8, l.max_surface_force).bind(9, l.failure_code()).run();
    }
    Statement s(db_, path_,
                "INSERT INTO runs(case_key, seq, pga, ok, stopped_early, steps, derailed, deviated, integrator, message, "
                "ida_failure, wall_s) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    for (std::size_t k = 0; k < c.result.runs.size(); ++k) {
      const SearchRun& run = c.result.runs[k];
      s.bind(1, c.key).bind(2, static_cast<int>(k)).bind(3, run.pga).bind(4, run.ok).bind(5, run.stopped_early)
          .bind(6, static_cast<long long>(run.steps)).bind(7, run.derailed).bind(8, run.deviated).bind(9, run.integrator)
          .bind(10, run.message).bind(11, run.ida_failure).bind(12, run.wall_seconds).run();
    }
    exec("COMMIT;");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK;", nullptr, nullptr, nullptr);
    throw;
  }
}

std::string StudyStore::dump(bool with_timings) const {
  std::ostringstream o;
  o << "meta\n";
  {
    Statement s(db_, path_, "SELECT key, value FROM meta ORDER BY key");
    while (s.step())
      if (with_timings || s.text(0).rfind("last_run", 0) != 0) o << "  " << s.text(0) << " = " << s.text(1) << "\n";
  }
  o << "motions\n";
  {
    Statement s(db_, path_, "SELECT name, input_hash, pga, pgv, dominance_time FROM motions ORDER BY name");
    while (s.step())
      o << "  " << s.text(0) << " " << s.text(1) << " " << exact(s.real(2)) << " " << exact(s.real(3)) << " "
        << exact(s.real(4)) << "\n";
  }
  o << "cases\n";
  {
    Statement s(db_, path_,
                "SELECT key, variant, motion, sub_case, input_hash, code_version, seed, status, reason, units, "
                "derailed_units, deviated_units, failed_units, runs, dofs, wall_s, started_at, finished_at, worker "
                "FROM cases ORDER BY key");
    while (s.step()) {
      o << "  " << s.text(0) << " | " << s.text(1) << " | " << s.text(2) << " | " << s.integer(3) << " | " << s.text(4)
        << " | " << s.text(5) << " | " << s.integer(6) << " | " << s.text(7) << " | " << s.text(8);
      for (int c = 9; c <= 14; ++c) o << " | " << s.integer(c);
      if (with_timings) o << " | " << exact(s.real(15, 0.0)) << " | " << s.text(16) << " | " << s.text(17) << " | " << s.text(18);
      o << "\n";
    }
  }
  o << "units\n";
  {
    Statement s(db_, path_,
                "SELECT case_key, unit, x_centre, pga_derailment, pga_deviation, safe_derailment, mode, "
                "max_surface_force, failed FROM units ORDER BY case_key, unit");
    while (s.step())
      o << "  " << s.text(0) << " " << s.integer(1) << " " << exact(s.real(2)) << " " << exact(s.real(3)) << " "
        << exact(s.real(4)) << " " << exact(s.real(5)) << " " << s.text(6) << " " << exact(s.real(7)) << " "
        << s.integer(8) << "\n";
  }
  o << "runs\n";
  {
    Statement s(db_, path_,
                "SELECT case_key, seq, pga, ok, stopped_early, steps, derailed, deviated, integrator, message, "
                "ida_failure, wall_s FROM runs ORDER BY case_key, seq");
    while (s.step()) {
      o << "  " << s.text(0) << " " << s.integer(1) << " " << exact(s.real(2));
      for (int c = 3; c <= 7; ++c) o << " " << s.integer(c);
      o << " " << s.text(8) << " | " << s.text(9) << " | " << s.text(10);
      if (with_timings) o << " | " << exact(s.real(11));
      o << "\n";
    }
  }
  return o.str();
}

// ---- The text form of a finished case (MPI messages) -----------------------------------

namespace {

// Fields: length-prefixed strings ("<n>:<bytes>"), numbers as exact decimal text, each
// followed by one space.
void put(std::string& o, const std::string& s) { o += std::to_string(s.size()) + ":" + s + " "; }
void put(std::string& o, double x) { o += exact(x) + " "; }
void put(std::string& o, long long x) { o += std::to_string(x) + " "; }

class Reader {
 public:
  explicit Reader(const std::string& t) : t_(t) {}
  std::string word() {
    const std::size_t e = t_.find(' ', p_);
    if (e == std::string::npos) bad();
    std::string w = t_.substr(p_, e - p_);
    p_ = e + 1;
    return w;
  }
  std::string str() {
    const std::size_t c = t_.find(':', p_);
    if (c == std::string::npos) bad();
    const std::size_t n = std::stoul(t_.substr(p_, c - p_));
    if (c + 1 + n + 1 > t_.size() || t_[c + 1 + n] != ' ') bad();
    std::string s = t_.substr(c + 1, n);
    p_ = c + 1 + n + 1;
    return s;
  }
  double real() {
    const std::string w = word();
    if (w == "inf") return kNoLimit;
    if (w == "-inf") return -kNoLimit;
    char* end = nullptr;
    const double x = std::strtod(w.c_str(), &end);
    if (end != w.c_str() + w.size()) bad();
    return x;
  }
  long long integer() {
    const std::string w = word();
    std::size_t used = 0;
    const long long x = std::stoll(w, &used);
    if (used != w.size()) bad();
    return x;
  }
  bool end() const { return p_ == t_.size(); }
  [[noreturn]] void bad() const { throw std::invalid_argument("malformed case text at byte " + std::to_string(p_)); }

 private:
  const std::string& t_;
  std::size_t p_ = 0;
};

}  // namespace

std::string encode_case(const StoredCase& c) {
  std::string o = "case1 ";
  put(o, c.key);
  put(o, c.variant);
  put(o, c.motion);
  put(o, static_cast<long long>(c.sub_case));
  put(o, c.input_hash);
  put(o, c.code_version);
  put(o, static_cast<long long>(c.seed));
  put(o, static_cast<long long>(c.status));
  put(o, c.reason);
  put(o, c.wall_seconds);
  put(o, c.started_at);
  put(o, c.finished_at);
  put(o, c.worker);
  put(o, static_cast<long long>(c.result.dofs));
  put(o, c.result.failure);
  put(o, static_cast<long long>(c.result.units.size()));
  for (const UnitLimit& u : c.result.units) {
    put(o, static_cast<long long>(u.unit));
    put(o, u.x_centre);
    put(o, u.pga_derailment);
    put(o, u.pga_deviation);
    put(o, u.safe_derailment);
    put(o, static_cast<long long>(u.mode));
    put(o, u.max_surface_force);
    put(o, static_cast<long long>(u.failure_code()));
  }
  put(o, static_cast<long long>(c.result.runs.size()));
  for (const SearchRun& r : c.result.runs) {
    put(o, r.pga);
    put(o, static_cast<long long>(r.ok));
    put(o, r.message);
    put(o, static_cast<long long>(r.stopped_early));
    put(o, static_cast<long long>(r.steps));
    put(o, r.wall_seconds);
    put(o, static_cast<long long>(r.derailed));
    put(o, static_cast<long long>(r.deviated));
    put(o, r.integrator);
    put(o, r.ida_failure);
  }
  return o;
}

StoredCase decode_case(const std::string& text) {
  Reader r(text);
  if (r.word() != "case1") r.bad();
  StoredCase c;
  c.key = r.str();
  c.variant = r.str();
  c.motion = r.str();
  c.sub_case = static_cast<int>(r.integer());
  c.input_hash = r.str();
  c.code_version = r.str();
  c.seed = static_cast<std::uint64_t>(r.integer());
  const long long st = r.integer();
  if (st < 0 || st > 2) r.bad();
  c.status = static_cast<CaseStatus>(st);
  c.reason = r.str();
  c.wall_seconds = r.real();
  c.started_at = r.str();
  c.finished_at = r.str();
  c.worker = r.str();
  c.result.sub_case.index = c.sub_case;
  c.result.dofs = static_cast<int>(r.integer());
  c.result.failure = r.str();
  c.result.wall_seconds = c.wall_seconds;
  const long long nu = r.integer();
  if (nu < 0 || nu > 1000000) r.bad();
  for (long long k = 0; k < nu; ++k) {
    UnitLimit u;
    u.unit = static_cast<int>(r.integer());
    u.x_centre = r.real();
    u.pga_derailment = r.real();
    u.pga_deviation = r.real();
    u.safe_derailment = r.real();
    const long long m = r.integer();
    if (m < 0 || m > static_cast<long long>(DerailmentMode::overturning)) r.bad();
    u.mode = static_cast<DerailmentMode>(m);
    u.max_surface_force = r.real();
    const long long code = r.integer();
    if (code < 0 || code > 2) r.bad();
    u.set_failure_code(static_cast<int>(code));
    c.result.units.push_back(u);
  }
  const long long nr = r.integer();
  if (nr < 0 || nr > 1000000) r.bad();
  for (long long k = 0; k < nr; ++k) {
    SearchRun s;
    s.pga = r.real();
    s.ok = r.integer() != 0;
    s.message = r.str();
    s.stopped_early = r.integer() != 0;
    s.steps = static_cast<long>(r.integer());
    s.wall_seconds = r.real();
    s.derailed = static_cast<int>(r.integer());
    s.deviated = static_cast<int>(r.integer());
    s.integrator = r.str();
    s.ida_failure = r.str();
    c.result.runs.push_back(s);
  }
  if (!r.end()) r.bad();
  return c;
}

}  // namespace railquake
