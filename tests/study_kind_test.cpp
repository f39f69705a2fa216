// The study engine knows no kind (study/study_engine.h, study_kind.h, issue 17): a toy kind
// defined here, with a table of its own, runs through the same engine as the fragility and
// shake-table studies, on one thread and on four with the same store, resumes what a kill
// left (a running row and missing ones) without redoing a finished case, keeps a failed case
// failed unless asked to retry, reruns every case whose hash changed, and refuses a store of
// another kind. Also the texts an MPI worker sends (an outcome, a shake-table limit) read
// back exactly, and malformed ones are refused.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "railquake/base/field_text.h"
#include "railquake/base/hash.h"
#include "railquake/study/shake_table_kind.h"
#include "railquake/study/study_engine.h"

namespace railquake {
namespace {

namespace fs = std::filesystem;

// Case i computes sum_{k<=i} k^2 / 7 (a number with a long expansion, to check that the
// store keeps doubles exactly); case "toy/3" fails with its reason. `version` is part of the
// hashes: a new version makes every stored case stale.
class ToyKind final : public StudyKind {
 public:
  explicit ToyKind(int cases, std::string version = "1") : cases_(cases), version_(std::move(version)) {}
  std::string kind() const override { return "toy"; }
  std::string name() const override { return "toy study"; }
  std::string file() const override { return "(in the test)"; }
  std::vector<PlannedCase> plan() const override {
    std::vector<PlannedCase> out;
    for (int i = 0; i < cases_; ++i) {
      const std::string key = "toy/" + std::to_string(i);
      out.push_back({key, hash_hex(fnv1a64("toy " + version_ + " " + key))});
    }
    return out;
  }
  void create_tables(CaseStore& store) const override {
    store.exec("CREATE TABLE IF NOT EXISTS toy_results(key TEXT PRIMARY KEY, value REAL NOT NULL);");
  }
  void start_rows(CaseStore& store, const PlannedCase& c) const override {
    StoreStatement(store, "DELETE FROM toy_results WHERE key = ?").bind(1, c.key).run();
  }
  void write_rows(CaseStore& store, const PlannedCase& c, const CaseOutcome& o) const override {
    start_rows(store, c);
    if (o.status != CaseStatus::done) return;
    FieldReader r(o.payload);
    StoreStatement(store, "INSERT INTO toy_results(key, value) VALUES(?, ?)").bind(1, c.key).bind(2, r.real()).run();
  }
  CaseOutcome run_case(const PlannedCase& c, const CaseContext& context) const override {
    ++calls;
    const int i = std::stoi(c.key.substr(4));
    if (context.note) context.note("toy case " + c.key);
    CaseOutcome out;
    if (i == 3) {
      out.status = CaseStatus::failed;
      out.reason = "three is unlucky";
      return out;
    }
    double sum = 0.0;
    for (int k = 0; k <= i; ++k) sum += k * k / 7.0;
    put_field(out.payload, sum);
    return out;
  }
  mutable std::atomic<int> calls{0};

 private:
  int cases_;
  std::string version_;
};

struct Dir {
  fs::path dir = fs::temp_directory_path() / ("railquake_kind_" + std::to_string(::getpid()) + "_" +
                                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
  Dir() {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Dir() { fs::remove_all(dir); }
  std::string store(const std::string& name) const { return (dir / name).string(); }
};

// What a run leaves that does not depend on the threads or on when it ran.
std::string dump(const CaseStore& s) {
  std::string out = s.dump_cases(false) + "toy_results\n";
  StoreStatement q(s, "SELECT key, value FROM toy_results ORDER BY key");
  while (q.step()) out += "  " + q.text(0) + " " + exact_text(q.real(1, 0.0)) + "\n";
  return out;
}

StudyRunOptions jobs(int n, bool retry_failed = false) {
  StudyRunOptions o;
  o.jobs = n;
  o.retry_failed = retry_failed;
  return o;
}

TEST(StudyEngine, AToyKindRunsOnThreadsAndTheStoreIsTheSame) {
  Dir d;
  ToyKind one(12), four(12);
  CaseStore a(d.store("one.sqlite")), b(d.store("four.sqlite"));
  int notes = 0;
  const StudyRunSummary s1 = run_study(one, a, jobs(1), [&](const StudyProgress& p) { notes += p.note ? 1 : 0; });
  const StudyRunSummary s4 = run_study(four, b, jobs(4));
  EXPECT_EQ(s1.planned, 12);
  EXPECT_EQ(s1.computed, 12);
  EXPECT_EQ(s1.failed, 1);  // toy/3
  EXPECT_EQ(notes, 12) << "each case's line of detail reaches the progress callback";
  EXPECT_EQ(s4.computed, 12);
  EXPECT_EQ(one.calls, 12);
  EXPECT_EQ(four.calls, 12);
  EXPECT_EQ(dump(a), dump(b));
  // The values as computed (exact: the store keeps IEEE doubles), and the failed case's reason.
  StoreStatement q(a, "SELECT value FROM toy_results WHERE key = 'toy/11'");
  ASSERT_TRUE(q.step());
  double sum = 0.0;
  for (int k = 0; k <= 11; ++k) sum += k * k / 7.0;
  EXPECT_EQ(q.real(0, 0.0), sum);
  const auto failed = a.record("toy/3");
  ASSERT_TRUE(failed.has_value());
  EXPECT_EQ(failed->status, CaseStatus::failed);
  EXPECT_EQ(failed->reason, "three is unlucky");
  EXPECT_EQ(failed->kind, "toy");
  EXPECT_EQ(a.meta("kind").value_or(""), "toy");
}

TEST(StudyEngine, AToyKindResumesWhatAKillLeftAndRerunsOnlyStaleOrRetriedCases) {
  Dir d;
  ToyKind ref_kind(8);
  CaseStore ref(d.store("ref.sqlite"));
  run_study(ref_kind, ref, jobs(1));

  // What a kill -9 leaves: toy/0 and toy/1 committed, toy/2 marked running, the rest missing.
  ToyKind kind(8);
  CaseStore s(d.store("killed.sqlite"));
  open_study(kind, s);
  const auto plan = kind.plan();
  for (int i : {0, 1}) commit_case(kind, s, plan[i], run_guarded_case(kind, plan[i], {}), "thread 0");
  mark_case_running(kind, s, plan[2], "thread 0");
  const auto rows = case_rows(kind, s);
  EXPECT_EQ(rows[1].state, CaseState::done);
  EXPECT_EQ(rows[2].state, CaseState::running);
  EXPECT_EQ(rows[3].state, CaseState::missing);
  kind.calls = 0;
  const StudyRunSummary resumed = run_study(kind, s, jobs(3));
  EXPECT_EQ(resumed.reused, 2);
  EXPECT_EQ(resumed.computed, 6);
  EXPECT_EQ(kind.calls, 6) << "a finished case was run again";
  EXPECT_EQ(dump(s), dump(ref));

  // Once more: nothing to do; the failed case stays failed unless asked.
  kind.calls = 0;
  EXPECT_EQ(run_study(kind, s, jobs(2)).computed, 0);
  EXPECT_EQ(kind.calls, 0);
  EXPECT_EQ(run_study(kind, s, jobs(2, true)).computed, 1);
  EXPECT_EQ(kind.calls, 1);

  // Another version of the inputs: every case is stale and run again.
  ToyKind changed(8, "2");
  EXPECT_EQ(case_rows(changed, s)[0].state, CaseState::stale);
  EXPECT_EQ(run_study(changed, s, jobs(2)).computed, 8);
  EXPECT_EQ(changed.calls, 8);
}

// The cases are handed out longest first by the walls of their earlier runs: a stale study
// (another code or other inputs) runs its long cases first, so that no worker is left with a
// long one at the end; a case without an earlier wall (missing, interrupted) counts as the
// median of the known ones; ties and a store without walls keep the plan order. The results
// are those of the plan order (the store is the same as a fresh run's).
TEST(StudyEngine, PendingCasesRunLongestFirstByTheWallsOfTheirEarlierRuns) {
  Dir d;
  ToyKind v1(7);
  CaseStore s(d.store("s.sqlite"));
  open_study(v1, s);
  const auto plan = v1.plan();
  auto names = [](const std::vector<PlannedCase>& cases) {
    std::string out;
    for (const PlannedCase& c : cases) out += c.key.substr(4) + " ";
    return out;
  };
  EXPECT_EQ(names(pending_cases(v1, s, false)), "0 1 2 3 4 5 6 ");  // nothing known: plan order
  // Earlier walls [s]: toy/0 1, toy/1 5, toy/2 3, toy/4 5 (a tie with toy/1), toy/6 2;
  // toy/5 interrupted (no wall), toy/3 never run. Known: 1 2 3 5 5, median 3.
  const double wall[] = {1.0, 5.0, 3.0, -1.0, 5.0, -1.0, 2.0};
  for (int i : {0, 1, 2, 4, 6}) {
    CaseOutcome o = run_guarded_case(v1, plan[i], {});
    o.wall_seconds = wall[i];
    commit_case(v1, s, plan[i], o, "thread 0");
  }
  mark_case_running(v1, s, plan[5], "thread 0");
  EXPECT_EQ(names(pending_cases(v1, s, false)), "3 5 ");  // the done ones are not pending
  ToyKind v2(7, "2");  // every row stale
  EXPECT_EQ(names(pending_cases(v2, s, false)), "1 4 2 3 5 6 0 ");
  v2.calls = 0;
  EXPECT_EQ(run_study(v2, s, jobs(2)).computed, 7);
  EXPECT_EQ(v2.calls, 7);
  ToyKind fresh(7, "2");
  CaseStore f(d.store("fresh.sqlite"));
  run_study(fresh, f, jobs(1));
  EXPECT_EQ(dump(s), dump(f));
}

// A study of another kind in the same store is refused, not mixed in.
class OtherKind final : public StudyKind {
 public:
  std::string kind() const override { return "other"; }
  std::string name() const override { return "other"; }
  std::string file() const override { return "-"; }
  std::vector<PlannedCase> plan() const override { return {}; }
  void create_tables(CaseStore&) const override {}
  void start_rows(CaseStore&, const PlannedCase&) const override {}
  void write_rows(CaseStore&, const PlannedCase&, const CaseOutcome&) const override {}
  CaseOutcome run_case(const PlannedCase&, const CaseContext&) const override { return {}; }
};

TEST(StudyEngine, AStoreOfAnotherKindIsRefused) {
  Dir d;
  ToyKind toy(2);
  CaseStore s(d.store("s.sqlite"));
  run_study(toy, s, jobs(1));
  OtherKind other;
  try {
    run_study(other, s, jobs(1));
    FAIL() << "an 'other' study ran in a toy store";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("holds a toy study, not a other study"), std::string::npos) << e.what();
  }
}

// A run_case that throws (memory) fails its case with the text; the others go on. The case
// that threw has no result, so its kind's write_rows is not asked to read one (a kind's
// reader of its own result text would refuse the empty text and stop the whole study).
class ThrowingKind final : public StudyKind {
 public:
  std::string kind() const override { return "throwing"; }
  std::string name() const override { return "t"; }
  std::string file() const override { return "-"; }
  std::vector<PlannedCase> plan() const override { return {{"a", "0"}, {"b", "0"}}; }
  void create_tables(CaseStore&) const override {}
  void start_rows(CaseStore&, const PlannedCase&) const override {}
  void write_rows(CaseStore&, const PlannedCase& c, const CaseOutcome& o) const override {
    if (o.payload.empty()) throw std::invalid_argument("write_rows of " + c.key + " without a result");
  }
  CaseOutcome run_case(const PlannedCase& c, const CaseContext&) const override {
    if (c.key == "a") throw std::runtime_error("out of toys");
    CaseOutcome done;
    done.payload = "b's result";
    return done;
  }
};

TEST(StudyEngine, AThrowingCaseIsFailedWithItsTextAndTheOthersRun) {
  Dir d;
  ThrowingKind k;
  CaseStore s(d.store("s.sqlite"));
  const StudyRunSummary sum = run_study(k, s, jobs(2));
  EXPECT_EQ(sum.computed, 2);
  EXPECT_EQ(sum.failed, 1);
  EXPECT_EQ(s.record("a")->reason, "out of toys");
  EXPECT_EQ(s.record("b")->status, CaseStatus::done);
}

TEST(StudyEngine, AnOutcomeTextReadsBackExactlyAndAMalformedOneIsRefused) {
  CaseOutcome o;
  o.status = CaseStatus::failed;
  o.reason = "a reason with spaces: and 3:colons ";
  o.wall_seconds = 0.1 + 0.2;
  o.payload = "12:binary\n\x01 text 0.30000000000000004 ";
  const std::string text = encode_outcome("II/3", "rank 2 host", o);
  const SentOutcome back = decode_outcome(text);
  EXPECT_EQ(back.key, "II/3");
  EXPECT_EQ(back.worker, "rank 2 host");
  EXPECT_EQ(back.outcome.status, o.status);
  EXPECT_EQ(back.outcome.reason, o.reason);
  EXPECT_EQ(back.outcome.wall_seconds, o.wall_seconds);  // bit for bit
  EXPECT_EQ(back.outcome.payload, o.payload);
  // Every cut of the text is refused (never read past its end, never a crash).
  for (std::size_t n = 0; n < text.size(); ++n) EXPECT_THROW(decode_outcome(text.substr(0, n)), std::invalid_argument) << n;
  EXPECT_THROW(decode_outcome(text + "x "), std::invalid_argument);
}

TEST(StudyEngine, AShakeTableLimitTextReadsBackExactly) {
  ShakeTableLimit l;
  l.speed_kmh = 270;
  l.frequency_hz = 1.25;
  l.status = ShakeTableLimit::Status::found;
  l.limit_amplitude = 0.153125;
  l.safe_amplitude = 0.15;
  l.mode = DerailmentMode::upper_centre_rolling;
  l.mechanism = DerailmentMode::flange_climb;
  l.criterion = DerailmentCriterion::climb_over;
  l.non_monotonic = true;
  l.non_monotonic_amplitudes = {0.2, 1.0 / 3.0};
  l.message = "a message";
  l.wall_seconds = 1.0 / 7.0;
  ShakeTableRun r;
  r.amplitude = 0.1;
  r.derailed = true;
  r.event.derailed = true;
  r.event.time = 2.0 / 3.0;
  r.event.wheel = 5;
  r.event.car = 0;
  r.event.criterion = DerailmentCriterion::lateral;
  r.event.mode = DerailmentMode::lower_centre_rolling;
  r.event.mechanism = DerailmentMode::rocking;
  r.event.correlation = -0.25;
  r.wheel = "car 1 wheelset 2 left";
  r.max_rise = -std::numeric_limits<double>::infinity();
  r.max_lateral_displacement = 0.07000000000000001;
  r.min_wheel_load = 12345.678;
  r.summary.integrator = "ida";
  r.summary.reason = TerminationReason::stopped_by_observer;
  r.summary.steps = 1234;
  r.summary.forced_setups = 7;
  r.summary.last_step = 1e-5;
  l.runs = {r, ShakeTableRun{}};
  const ShakeTableLimit back = decode_shake_table_limit(encode_shake_table_limit(l));
  // The report's three files come from these fields: equal texts mean equal fields.
  EXPECT_EQ(shake_table_csv({back}), shake_table_csv({l}));
  EXPECT_EQ(shake_table_runs_csv({back}), shake_table_runs_csv({l}));
  EXPECT_EQ(back.runs[0].summary.to_json(), l.runs[0].summary.to_json());
  EXPECT_EQ(back.runs[0].event.correlation, -0.25);
  EXPECT_EQ(back.runs[0].event.car, 0);
  EXPECT_EQ(back.non_monotonic_amplitudes, l.non_monotonic_amplitudes);
  EXPECT_THROW(decode_shake_table_limit("shake1 270 "), std::invalid_argument);
  EXPECT_THROW(decode_shake_table_limit("shake2 " + encode_shake_table_limit(l).substr(7)), std::invalid_argument);
}

}  // namespace
}  // namespace railquake
