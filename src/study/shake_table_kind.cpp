#include "railquake/study/shake_table_kind.h"

#include <algorithm>
#include <charconv>
#include <stdexcept>

#include "railquake/base/field_text.h"
#include "railquake/base/hash.h"
#include "railquake/study/study_engine.h"

namespace railquake {

namespace {

std::string shortest(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

void put_int(std::string& o, long long x) { put_field(o, x); }

constexpr long long kLastMode = static_cast<long long>(DerailmentMode::overturning);
constexpr long long kLastCriterion = static_cast<long long>(DerailmentCriterion::overturning);
constexpr long long kLastStatus = static_cast<long long>(ShakeTableLimit::Status::solver_failure);

}  // namespace

std::string shake_table_case_key(double speed_kmh, double frequency_hz) {
  return "v" + shortest(speed_kmh) + "_f" + shortest(frequency_hz);
}

std::string encode_shake_table_limit(const ShakeTableLimit& l) {
  std::string o = "shake1 ";
  put_field(o, l.speed_kmh);
  put_field(o, l.frequency_hz);
  put_int(o, static_cast<long long>(l.status));
  put_field(o, l.limit_amplitude);
  put_field(o, l.safe_amplitude);
  put_int(o, static_cast<long long>(l.mode));
  put_int(o, static_cast<long long>(l.mechanism));
  put_int(o, static_cast<long long>(l.criterion));
  put_int(o, l.non_monotonic ? 1 : 0);
  put_int(o, static_cast<long long>(l.non_monotonic_amplitudes.size()));
  for (double a : l.non_monotonic_amplitudes) put_field(o, a);
  put_field(o, l.message);
  put_field(o, l.wall_seconds);
  put_int(o, static_cast<long long>(l.runs.size()));
  for (const ShakeTableRun& r : l.runs) {
    put_field(o, r.amplitude);
    put_int(o, r.derailed ? 1 : 0);
    const DerailmentEvent& e = r.event;
    put_int(o, e.derailed ? 1 : 0);
    put_field(o, e.time);
    put_int(o, e.wheel);
    put_int(o, e.car);
    put_int(o, static_cast<long long>(e.criterion));
    put_int(o, static_cast<long long>(e.mode));
    put_int(o, static_cast<long long>(e.mechanism));
    put_field(o, e.correlation);
    put_field(o, r.wheel);
    for (double x : {r.max_lateral_displacement, r.max_rise, r.time_above_flange, r.rise_exceeded_at, r.min_wheel_load,
                     r.max_body_roll, r.max_wheelset_roll})
      put_field(o, x);
    put_run_summary(o, r.summary);
  }
  return o;
}

ShakeTableLimit decode_shake_table_limit(const std::string& text) {
  FieldReader r(text, "shake-table result");
  if (r.word() != "shake1") r.bad();
  ShakeTableLimit l;
  l.speed_kmh = r.real();
  l.frequency_hz = r.real();
  l.status = static_cast<ShakeTableLimit::Status>(r.integer_in(0, kLastStatus));
  l.limit_amplitude = r.real();
  l.safe_amplitude = r.real();
  l.mode = static_cast<DerailmentMode>(r.integer_in(0, kLastMode));
  l.mechanism = static_cast<DerailmentMode>(r.integer_in(0, kLastMode));
  l.criterion = static_cast<DerailmentCriterion>(r.integer_in(0, kLastCriterion));
  l.non_monotonic = r.integer_in(0, 1) != 0;
  const long long na = r.integer_in(0, 1000000);
  for (long long k = 0; k < na; ++k) l.non_monotonic_amplitudes.push_back(r.real());
  l.message = r.str();
  l.wall_seconds = r.real();
  const long long nr = r.integer_in(0, 1000000);
  for (long long k = 0; k < nr; ++k) {
    ShakeTableRun run;
    run.amplitude = r.real();
    run.derailed = r.integer_in(0, 1) != 0;
    DerailmentEvent& e = run.event;
    e.derailed = r.integer_in(0, 1) != 0;
    e.time = r.real();
    e.wheel = static_cast<int>(r.integer_in(-1, 1000000));
    e.car = static_cast<int>(r.integer_in(-1, 1000000));
    e.criterion = static_cast<DerailmentCriterion>(r.integer_in(0, kLastCriterion));
    e.mode = static_cast<DerailmentMode>(r.integer_in(0, kLastMode));
    e.mechanism = static_cast<DerailmentMode>(r.integer_in(0, kLastMode));
    e.correlation = r.real();
    run.wheel = r.str();
    for (double* x : {&run.max_lateral_displacement, &run.max_rise, &run.time_above_flange, &run.rise_exceeded_at,
                      &run.min_wheel_load, &run.max_body_roll, &run.max_wheelset_roll})
      *x = r.real();
    run.summary = read_run_summary(r);
    l.runs.push_back(std::move(run));
  }
  if (!r.end()) r.bad();
  return l;
}

ShakeTableKind::ShakeTableKind(ShakeTableStudy study) : study_(std::move(study)) {
  std::string why;
  if (!study_.IsValid(&why)) throw std::invalid_argument("shake-table study: " + why);
  const std::string inputs = "shake_table file " + hash_hex(study_.source_hash) + " vehicle " + hash_hex(study_.vehicle_hash);
  for (double v : study_.speeds_kmh)
    for (double f : study_.frequencies_hz) {
      const std::string key = shake_table_case_key(v, f);
      plan_.push_back({key, hash_hex(fnv1a64(railquake_code_identity() + "\n" + inputs + "\ncase:" + key))});
      tasks_.push_back({v, f});
    }
}

std::vector<PlannedCase> ShakeTableKind::plan() const { return plan_; }

void ShakeTableKind::create_tables(CaseStore& store) const {
  store.exec(R"sql(
CREATE TABLE IF NOT EXISTS shake_table_limits(key TEXT PRIMARY KEY, speed_kmh REAL NOT NULL, frequency_hz REAL NOT NULL,
  status TEXT NOT NULL, limit_amplitude REAL, safe_amplitude REAL, mode TEXT NOT NULL, mechanism TEXT NOT NULL,
  criterion TEXT NOT NULL, non_monotonic INTEGER NOT NULL, runs INTEGER NOT NULL, message TEXT NOT NULL,
  result TEXT NOT NULL);
)sql");
}

void ShakeTableKind::start_rows(CaseStore& store, const PlannedCase& c) const {
  StoreStatement(store, "DELETE FROM shake_table_limits WHERE key = ?").bind(1, c.key).run();
}

void ShakeTableKind::write_rows(CaseStore& store, const PlannedCase& c, const CaseOutcome& outcome) const {
  start_rows(store, c);
  const ShakeTableLimit l = decode_shake_table_limit(outcome.payload);
  StoreStatement(store,
                 "INSERT INTO shake_table_limits(key, speed_kmh, frequency_hz, status, limit_amplitude, safe_amplitude, "
                 "mode, mechanism, criterion, non_monotonic, runs, message, result) "
                 "VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)")
      .bind(1, c.key).bind(2, l.speed_kmh).bind(3, l.frequency_hz).bind(4, to_string(l.status))
      .bind(5, l.limit_amplitude).bind(6, l.safe_amplitude).bind(7, to_string(l.mode)).bind(8, to_string(l.mechanism))
      .bind(9, to_string(l.criterion)).bind(10, l.non_monotonic).bind(11, static_cast<int>(l.runs.size()))
      .bind(12, l.message).bind(13, outcome.payload).run();
}

CaseOutcome ShakeTableKind::run_case(const PlannedCase& c, const CaseContext&) const {
  const std::size_t i = plan_index(plan_, c.key);
  const double speed = tasks_[i].speed_kmh, frequency = tasks_[i].frequency_hz;
  const ShakeTableLimit l = search_shake_table_limit(
      study_, speed, frequency, [&](double amplitude) { return run_shake_table_case(study_, speed, frequency, amplitude); });
  CaseOutcome out;
  out.status = l.status == ShakeTableLimit::Status::solver_failure ? CaseStatus::failed : CaseStatus::done;
  out.reason = out.status == CaseStatus::failed ? l.message : "";
  out.wall_seconds = l.wall_seconds;
  out.payload = encode_shake_table_limit(l);
  return out;
}

std::vector<ShakeTableLimit> run_shake_table(const ShakeTableStudy& study, int jobs,
                                             const std::function<void(const ShakeTableProgress&)>& progress) {
  ShakeTableKind kind(study);
  CaseStore store(":memory:");
  StudyRunOptions o;
  o.jobs = std::max(1, jobs);
  run_study(kind, store, o, [&](const StudyProgress& p) {
    if (!progress || p.note) return;
    ShakeTableProgress s;
    s.done = p.done;
    s.total = p.total;
    s.failures = p.failures;
    progress(s);
  });
  ComposedShakeTable c = compose_shake_table(kind, store);
  if (!c.missing.empty()) throw std::logic_error("shake-table study: case " + c.missing.front() + " has no result");
  return std::move(c.limits);
}

ComposedShakeTable compose_shake_table(const ShakeTableKind& kind, const CaseStore& store) {
  ComposedShakeTable out;
  for (const std::string& text : stored_results(kind, store, "shake_table_limits", out.missing))
    out.limits.push_back(decode_shake_table_limit(text));
  return out;
}

}  // namespace railquake
