#include "railquake/study/fragility_store.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace railquake {

namespace {

DerailmentMode mode_from(const std::string& s) {
  // Every mode of the enum, none .. overturning (a store written after issue 15 holds all).
  for (int k = 0; k <= static_cast<int>(DerailmentMode::overturning); ++k)
    if (s == to_string(static_cast<DerailmentMode>(k))) return static_cast<DerailmentMode>(k);
  throw std::invalid_argument("unknown derailment mode '" + s + "'");
}

constexpr const char* kFragilitySchema = R"sql(
CREATE TABLE IF NOT EXISTS motions(name TEXT PRIMARY KEY, input_hash TEXT NOT NULL, pga REAL NOT NULL,
  pgv REAL NOT NULL, dominance_time REAL NOT NULL);
CREATE TABLE IF NOT EXISTS fragility_cases(key TEXT PRIMARY KEY, variant TEXT NOT NULL, motion TEXT NOT NULL,
  sub_case INTEGER NOT NULL, seed INTEGER NOT NULL, units INTEGER, derailed_units INTEGER, deviated_units INTEGER,
  failed_units INTEGER, runs INTEGER, dofs INTEGER);
CREATE TABLE IF NOT EXISTS units(case_key TEXT NOT NULL, unit INTEGER NOT NULL, x_centre REAL NOT NULL,
  pga_derailment REAL, pga_deviation REAL, safe_derailment REAL NOT NULL, mode TEXT NOT NULL,
  max_surface_force REAL NOT NULL, failed INTEGER NOT NULL, PRIMARY KEY(case_key, unit));
CREATE TABLE IF NOT EXISTS runs(case_key TEXT NOT NULL, seq INTEGER NOT NULL, pga REAL NOT NULL,
  ok INTEGER NOT NULL, stopped_early INTEGER NOT NULL, steps INTEGER NOT NULL, derailed INTEGER NOT NULL,
  deviated INTEGER NOT NULL, integrator TEXT NOT NULL, message TEXT NOT NULL, ida_failure TEXT NOT NULL,
  wall_s REAL NOT NULL, PRIMARY KEY(case_key, seq));
)sql";

// The shared row joined with the kind's: a case marked running by the generic engine has
// no fragility_cases row yet (its inputs come from the plan), so the join is a left one.
constexpr const char* kCaseSelect =
    "SELECT c.key, f.variant, f.motion, f.sub_case, c.input_hash, c.code_version, f.seed, c.status, c.reason, f.dofs, "
    "c.wall_s, c.started_at, c.finished_at, c.worker FROM cases c LEFT JOIN fragility_cases f ON f.key = c.key";

StoredCase case_row(const StoreStatement& s) {
  StoredCase c;
  c.key = s.text(0);
  c.variant = s.text(1);
  c.motion = s.text(2);
  c.sub_case = static_cast<int>(s.integer(3));
  c.input_hash = s.text(4);
  c.code_version = s.text(5);
  c.seed = static_cast<std::uint64_t>(s.integer(6));
  c.status = case_status_from(s.text(7));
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

std::string case_key(const std::string& variant, const std::string& motion, int sub_case) {
  return (variant.empty() ? std::string() : variant + "/") + motion + "/" + std::to_string(sub_case);
}

void create_fragility_tables(CaseStore& store) { store.exec(kFragilitySchema); }

void put_motion(CaseStore& store, const StoredMotion& m) {
  StoreStatement(store, "INSERT OR REPLACE INTO motions(name, input_hash, pga, pgv, dominance_time) VALUES(?, ?, ?, ?, ?)")
      .bind(1, m.name).bind(2, m.input_hash).bind(3, m.pga).bind(4, m.pgv).bind(5, m.dominance_time).run();
}

std::optional<StoredMotion> stored_motion(const CaseStore& store, const std::string& name) {
  StoreStatement s(store, "SELECT name, input_hash, pga, pgv, dominance_time FROM motions WHERE name = ?");
  s.bind(1, name);
  if (!s.step()) return std::nullopt;
  return StoredMotion{s.text(0), s.text(1), s.real(2, kNoLimit), s.real(3, kNoLimit), s.real(4, kNoLimit)};
}

std::optional<StoredCase> find_fragility_case(const CaseStore& store, const std::string& key) {
  StoreStatement s(store, std::string(kCaseSelect) + " WHERE c.key = ?");
  s.bind(1, key);
  if (!s.step()) return std::nullopt;
  StoredCase c = case_row(s);
  StoreStatement u(store,
                   "SELECT unit, x_centre, pga_derailment, pga_deviation, safe_derailment, mode, max_surface_force, failed "
                   "FROM units WHERE case_key = ? ORDER BY unit");
  u.bind(1, key);
  while (u.step()) {
    UnitLimit l;
    l.unit = static_cast<int>(u.integer(0));
    l.x_centre = u.real(1, kNoLimit);
    l.pga_derailment = u.real(2, kNoLimit);
    l.pga_deviation = u.real(3, kNoLimit);
    l.safe_derailment = u.real(4, kNoLimit);
    l.mode = mode_from(u.text(5));
    l.max_surface_force = u.real(6, kNoLimit);
    const long long code = u.integer(7);
    if (code < 0 || code > 2)
      throw StoreError("study store " + store.path() + ": unit " + std::to_string(l.unit) + " of case " + key +
                       " has failed = " + std::to_string(code) + " (0, 1 or 2)");
    l.set_failure_code(static_cast<int>(code));
    c.result.units.push_back(l);
  }
  StoreStatement r(store,
                   "SELECT pga, ok, stopped_early, steps, derailed, deviated, integrator, message, ida_failure, wall_s "
                   "FROM runs WHERE case_key = ? ORDER BY seq");
  r.bind(1, key);
  while (r.step()) {
    SearchRun run;
    run.pga = r.real(0, kNoLimit);
    run.ok = r.integer(1) != 0;
    run.stopped_early = r.integer(2) != 0;
    run.steps = static_cast<long>(r.integer(3));
    run.derailed = static_cast<int>(r.integer(4));
    run.deviated = static_cast<int>(r.integer(5));
    run.integrator = r.text(6);
    run.message = r.text(7);
    run.ida_failure = r.text(8);
    run.wall_seconds = r.real(9, kNoLimit);
    c.result.runs.push_back(run);
  }
  return c;
}

std::vector<StoredCase> list_fragility_cases(const CaseStore& store) {
  StoreStatement s(store, std::string(kCaseSelect) + " ORDER BY c.key");
  std::vector<StoredCase> out;
  while (s.step()) out.push_back(case_row(s));
  return out;
}

CaseRecord record_of(const StoredCase& c) {
  CaseRecord r;
  r.key = c.key;
  r.kind = "fragility";
  r.input_hash = c.input_hash;
  r.code_version = c.code_version;
  r.status = c.status;
  r.reason = c.reason;
  r.wall_seconds = c.wall_seconds;
  r.started_at = c.started_at;
  r.finished_at = c.finished_at;
  r.worker = c.worker;
  return r;
}

void write_fragility_rows(CaseStore& store, const StoredCase& c) {
  for (const char* sql : {"DELETE FROM units WHERE case_key = ?", "DELETE FROM runs WHERE case_key = ?",
                          "DELETE FROM fragility_cases WHERE key = ?"})
    StoreStatement(store, sql).bind(1, c.key).run();
  const bool running = c.status == CaseStatus::running;
  int derailed = 0, deviated = 0, failed = 0;
  if (!running)
    for (const UnitLimit& u : c.result.units) {
      derailed += std::isfinite(u.pga_derailment) ? 1 : 0;
      deviated += std::isfinite(u.pga_deviation) ? 1 : 0;
      failed += u.failed ? 1 : 0;
    }
  StoreStatement(store,
                 "INSERT INTO fragility_cases(key, variant, motion, sub_case, seed, units, derailed_units, deviated_units, "
                 "failed_units, runs, dofs) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)")
      .bind(1, c.key).bind(2, c.variant).bind(3, c.motion).bind(4, c.sub_case).bind(5, static_cast<long long>(c.seed))
      .bind(6, running ? 0 : static_cast<int>(c.result.units.size())).bind(7, derailed).bind(8, deviated).bind(9, failed)
      .bind(10, running ? 0 : static_cast<int>(c.result.runs.size())).bind(11, c.result.dofs).run();
  if (running) return;
  StoreStatement u(store,
                   "INSERT INTO units(case_key, unit, x_centre, pga_derailment, pga_deviation, safe_derailment, mode, "
                   "max_surface_force, failed) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?)");
  for (const UnitLimit& l : c.result.units) {
    u.bind(1, c.key).bind(2, l.unit).bind(3, l.x_centre).bind(4, l.pga_derailment).bind(5, l.pga_deviation)
        .bind(6, l.safe_derailment).bind(7, to_string(l.mode)).bind(8, l.max_surface_force).bind(9, l.failure_code()).run();
  }
  StoreStatement s(store,
                   "INSERT INTO runs(case_key, seq, pga, ok, stopped_early, steps, derailed, deviated, integrator, message, "
                   "ida_failure, wall_s) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  for (std::size_t k = 0; k < c.result.runs.size(); ++k) {
    const SearchRun& run = c.result.runs[k];
    s.bind(1, c.key).bind(2, static_cast<int>(k)).bind(3, run.pga).bind(4, run.ok).bind(5, run.stopped_early)
        .bind(6, static_cast<long long>(run.steps)).bind(7, run.derailed).bind(8, run.deviated).bind(9, run.integrator)
        .bind(10, run.message).bind(11, run.ida_failure).bind(12, run.wall_seconds).run();
  }
}

std::string dump_fragility_tables(const CaseStore& store, bool with_timings) {
  std::ostringstream o;
  o << "motions\n";
  {
    StoreStatement s(store, "SELECT name, input_hash, pga, pgv, dominance_time FROM motions ORDER BY name");
    while (s.step())
      o << "  " << s.text(0) << " " << s.text(1) << " " << exact_text(s.real(2, kNoLimit)) << " "
        << exact_text(s.real(3, kNoLimit)) << " " << exact_text(s.real(4, kNoLimit)) << "\n";
  }
  o << "fragility_cases\n";
  {
    StoreStatement s(store,
                     "SELECT key, variant, motion, sub_case, seed, units, derailed_units, deviated_units, failed_units, "
                     "runs, dofs FROM fragility_cases ORDER BY key");
    while (s.step()) {
      o << "  " << s.text(0) << " | " << s.text(1) << " | " << s.text(2) << " | " << s.integer(3) << " | " << s.integer(4);
      for (int c = 5; c <= 10; ++c) o << " | " << s.integer(c);
      o << "\n";
    }
  }
  o << "units\n";
  {
    StoreStatement s(store,
                     "SELECT case_key, unit, x_centre, pga_derailment, pga_deviation, safe_derailment, mode, "
                     "max_surface_force, failed FROM units ORDER BY case_key, unit");
    while (s.step())
      o << "  " << s.text(0) << " " << s.integer(1) << " " << exact_text(s.real(2, kNoLimit)) << " "
        << exact_text(s.real(3, kNoLimit)) << " " << exact_text(s.real(4, kNoLimit)) << " "
        << exact_text(s.real(5, kNoLimit)) << " " << s.text(6) << " " << exact_text(s.real(7, kNoLimit)) << " "
        << s.integer(8) << "\n";
  }
  o << "runs\n";
  {
    StoreStatement s(store,
                     "SELECT case_key, seq, pga, ok, stopped_early, steps, derailed, deviated, integrator, message, "
                     "ida_failure, wall_s FROM runs ORDER BY case_key, seq");
    while (s.step()) {
      o << "  " << s.text(0) << " " << s.integer(1) << " " << exact_text(s.real(2, kNoLimit));
      for (int c = 3; c <= 7; ++c) o << " " << s.integer(c);
      o << " " << s.text(8) << " | " << s.text(9) << " | " << s.text(10);
      if (with_timings) o << " | " << exact_text(s.real(11, kNoLimit));
      o << "\n";
    }
  }
  return o.str();
}

FragilityStore::FragilityStore(const std::string& path, Mode mode) : CaseStore(path, mode) {
  if (mode != Mode::read_only) create_fragility_tables(*this);
}

void FragilityStore::mark_running(const StoredCase& c) {
  StoredCase r = c;
  r.status = CaseStatus::running;
  r.result.units.clear();
  r.result.runs.clear();
  CaseStore::mark_running(record_of(r), [&] { write_fragility_rows(*this, r); });
}

void FragilityStore::commit(const StoredCase& c) {
  if (c.status == CaseStatus::running) throw std::invalid_argument("commit: a case must be done or failed");
  CaseStore::commit(record_of(c), [&] { write_fragility_rows(*this, c); });
}

std::string FragilityStore::dump(bool with_timings) const {
  return dump_cases(with_timings) + dump_fragility_tables(*this, with_timings);
}

// ---- The text form of a finished case (MPI messages) -----------------------------------

namespace {

void put(std::string& o, const std::string& s) { put_field(o, s); }
void put(std::string& o, double x) { put_field(o, x); }
void put(std::string& o, long long x) { put_field(o, x); }
using Reader = FieldReader;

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
