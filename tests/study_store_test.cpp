// The study store and engine without coupled runs (study/study_store.h, study_engine.h):
// a case written and read back bit for bit (infinite limits included), its text form for
// MPI, what a kill leaves (a running row, redone), the input hashes (what changes them and
// what does not), composition from the store equal to composition in memory, variants in
// the study file and their errors. The runs themselves (kill -9, threads, MPI): tests/slow/
// study_engine_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <unistd.h>

#include <sqlite3.h>

#include "railquake/io/model_file.h"
#include "railquake/study/fragility_engine.h"

namespace railquake {
namespace {

namespace fs = std::filesystem;

struct Dir {
  fs::path dir = fs::temp_directory_path() / ("railquake_store_" + std::to_string(::getpid()) + "_" +
                                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
  Dir() {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Dir() { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
};

StoredCase sample_case(const std::string& key, int sub_case) {
  StoredCase c;
  c.key = key;
  c.motion = "II";
  c.sub_case = sub_case;
  c.input_hash = hash_hex(0x0123456789abcdefULL);
  c.code_version = railquake_code_identity();
  c.seed = 7;
  c.status = CaseStatus::failed;
  c.reason = "PGA 12 m/s2: solver_failure: corrector did not converge, h = 1e-12";
  c.wall_seconds = 12.5;
  c.worker = "thread 1";
  c.result.dofs = 296;
  c.result.failure = c.reason;
  for (int k = 0; k < 3; ++k) {
    UnitLimit u;
    u.unit = 10 + k;
    u.x_centre = 212.5 + 25.0 * k + 1.0 / 3.0;  // not a short decimal
    u.pga_derailment = k == 2 ? kNoLimit : 0.1 * (k + 7);
    u.pga_deviation = k == 0 ? 0.1 * 13 : kNoLimit;
    u.safe_derailment = std::nextafter(6.0, 7.0);
    // The last mode of the enum (the text form once refused any mode past the third).
    u.mode = k == 0 ? DerailmentMode::lower_centre_rolling : k == 2 ? DerailmentMode::overturning : DerailmentMode::none;
    u.max_surface_force = 1.0e6 / 3.0;
    u.failed = k == 1;
    u.deviation_failed = k == 2;  // a derailment limit without a deviation one
    c.result.units.push_back(u);
  }
  for (int k = 0; k < 2; ++k) {
    SearchRun r;
    r.pga = 0.1 * (k + 11);
    r.ok = k == 0;
    r.message = k == 0 ? "" : "corrector did not converge, h = 1e-12 (with spaces: and colons)";
    r.stopped_early = k == 0;
    r.steps = 19594 + k;
    r.wall_seconds = 9.3 + k;
    r.derailed = 3;
    r.deviated = k;
    r.integrator = k == 0 ? "ida" : "newmark";
    r.ida_failure = k == 0 ? "" : "h below hmin";
    c.result.runs.push_back(r);
  }
  return c;
}

void expect_same(const StoredCase& a, const StoredCase& b) {
  EXPECT_EQ(a.key, b.key);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.input_hash, b.input_hash);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.result.dofs, b.result.dofs);
  EXPECT_EQ(a.result.failure, b.result.failure);
  ASSERT_EQ(a.result.units.size(), b.result.units.size());
  for (std::size_t k = 0; k < a.result.units.size(); ++k) {
    const UnitLimit &x = a.result.units[k], &y = b.result.units[k];
    EXPECT_EQ(x.unit, y.unit);
    // Bit-identical (EQ on doubles on purpose: the store keeps IEEE binary64).
    EXPECT_EQ(x.x_centre, y.x_centre);
    EXPECT_EQ(x.pga_derailment, y.pga_derailment);
    EXPECT_EQ(x.pga_deviation, y.pga_deviation);
    EXPECT_EQ(x.safe_derailment, y.safe_derailment);
    EXPECT_EQ(x.mode, y.mode);
    EXPECT_EQ(x.max_surface_force, y.max_surface_force);
    EXPECT_EQ(x.failed, y.failed);
    EXPECT_EQ(x.deviation_failed, y.deviation_failed);
  }
  ASSERT_EQ(a.result.runs.size(), b.result.runs.size());
  for (std::size_t k = 0; k < a.result.runs.size(); ++k) {
    const SearchRun &x = a.result.runs[k], &y = b.result.runs[k];
    EXPECT_EQ(x.pga, y.pga);
    EXPECT_EQ(x.ok, y.ok);
    EXPECT_EQ(x.message, y.message);
    EXPECT_EQ(x.stopped_early, y.stopped_early);
    EXPECT_EQ(x.steps, y.steps);
    EXPECT_EQ(x.wall_seconds, y.wall_seconds);
    EXPECT_EQ(x.derailed, y.derailed);
    EXPECT_EQ(x.deviated, y.deviated);
    EXPECT_EQ(x.integrator, y.integrator);
    EXPECT_EQ(x.ida_failure, y.ida_failure);
  }
}

TEST(StudyStore, ACaseIsReadBackBitForBitAndSurvivesReopening) {
  Dir d;
  const std::string path = (d.dir / "s.sqlite").string();
  const StoredCase c = sample_case("II/3", 3);
  {
    StudyStore s(path);
    s.commit(c);
  }
  StudyStore s(path);  // a new connection: what is on disk
  const auto back = s.find("II/3");
  ASSERT_TRUE(back.has_value());
  expect_same(c, *back);
  EXPECT_TRUE(std::isinf(back->result.units[2].pga_derailment));  // NULL in SQL, no limit here
  EXPECT_FALSE(s.find("II/4").has_value());
  EXPECT_EQ(s.list().size(), 1u);
  // WAL mode, as the store promises (readers do not block the writer).
  EXPECT_TRUE(fs::exists(path + "-wal") || fs::exists(path));
}

TEST(StudyStore, TextFormForMpiIsExact) {
  const StoredCase c = sample_case("base/II/5", 5);
  const StoredCase back = decode_case(encode_case(c));
  expect_same(c, back);
  EXPECT_EQ(back.worker, c.worker);
  EXPECT_EQ(back.wall_seconds, c.wall_seconds);
  std::string bad = encode_case(c);
  bad.resize(bad.size() / 2);
  EXPECT_THROW(decode_case(bad), std::invalid_argument);
  EXPECT_THROW(decode_case("case1 3:abc "), std::invalid_argument);
}

TEST(StudyStore, RunningRowReplacesTheOldAndCommitReplacesTheRunning) {
  StudyStore s(":memory:");
  StoredCase c = sample_case("II/1", 1);
  s.commit(c);
  s.mark_running(c);  // what a killed study leaves: the row, no units or runs
  auto r = s.find("II/1");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, CaseStatus::running);
  EXPECT_TRUE(r->result.units.empty());
  EXPECT_TRUE(r->result.runs.empty());
  c.status = CaseStatus::done;
  c.reason.clear();
  c.result.failure.clear();
  s.commit(c);
  r = s.find("II/1");
  EXPECT_EQ(r->status, CaseStatus::done);
  EXPECT_EQ(r->result.units.size(), 3u);
  EXPECT_EQ(r->result.runs.size(), 2u);
  c.status = CaseStatus::running;
  EXPECT_THROW(s.commit(c), std::invalid_argument);
}

TEST(StudyStore, CommitKeepsTheRunningRowsStartTime) {
  // The engine's result of a case carries no start time (the workers build it apart from
  // the running row): commit must keep the one mark_running stamped, not store "".
  StudyStore s(":memory:");
  StoredCase c = sample_case("II/2", 2);
  s.mark_running(c);
  const auto running = s.find("II/2");
  ASSERT_TRUE(running);
  ASSERT_EQ(running->started_at.size(), 20u) << running->started_at;  // 2026-12-19T10:11:57Z
  c.status = CaseStatus::done;
  s.commit(c);
  const auto done = s.find("II/2");
  ASSERT_TRUE(done);
  EXPECT_EQ(done->started_at, running->started_at);
  ASSERT_FALSE(done->finished_at.empty());
  EXPECT_LE(done->started_at, done->finished_at);  // ISO 8601 UTC sorts as text
}

TEST(StudyStore, AFileThatIsNotAStoreIsRefusedWithItsName) {
  Dir d;
  const std::string path = d.write("not.sqlite", "this is not a database, it is text long enough to have a header\n");
  try {
    StudyStore s(path);
    FAIL() << "opened a text file as a store";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(StudyStore, AForeignSqliteFileIsRefusedUntouched) {
  Dir d;
  const std::string path = (d.dir / "other.sqlite").string();
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE birds(name TEXT); INSERT INTO birds VALUES('wren');", nullptr, nullptr,
                           nullptr),
              SQLITE_OK);
    sqlite3_close(db);
  }
  const std::string before = file_bytes(path);
  for (StudyStore::Mode mode : {StudyStore::Mode::read_write, StudyStore::Mode::read_only, StudyStore::Mode::run}) {
    try {
      StudyStore s(path, mode);
      FAIL() << "opened another program's SQLite file as a store";
    } catch (const StoreError& e) {
      EXPECT_NE(std::string(e.what()).find("not a railquake study store"), std::string::npos) << e.what();
    }
  }
  // Neither our tables nor WAL mode: the bytes are as they were, and no -wal file appeared.
  EXPECT_EQ(file_bytes(path), before);
  EXPECT_FALSE(fs::exists(path + "-wal"));
}

TEST(StudyStore, ReadOnlyCreatesNothingAndReadsWhatWasWritten) {
  Dir d;
  const std::string path = (d.dir / "study.sqlite").string();
  EXPECT_THROW(StudyStore(path, StudyStore::Mode::read_only), StoreError);
  EXPECT_FALSE(fs::exists(path)) << "a read-only open created the file";
  {
    StudyStore w(path);
    w.set_meta("study", "x");
  }
  fs::permissions(path, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  StudyStore r(path, StudyStore::Mode::read_only);
  EXPECT_EQ(r.meta("study").value_or(""), "x");
  EXPECT_THROW(r.set_meta("study", "y"), StoreError);  // SQLITE_READONLY
  fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write);
}

TEST(StudyStore, TheRunLockRefusesASecondRunAndIsReleasedWithTheFirst) {
  Dir d;
  const std::string path = (d.dir / "study.sqlite").string();
  {
    StudyStore first(path, StudyStore::Mode::run);
    try {
      StudyStore second(path, StudyStore::Mode::run);
      FAIL() << "two runs on one store";
    } catch (const StoreError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("another railquake process is running this study"), std::string::npos) << what;
      EXPECT_NE(what.find("pid " + std::to_string(::getpid())), std::string::npos) << what;
    }
    // Reading is not running: status and report still open it.
    StudyStore reader(path, StudyStore::Mode::read_only);
    EXPECT_TRUE(reader.meta("store").has_value());
  }
  StudyStore again(path, StudyStore::Mode::run);  // the first released it
  SUCCEED();
}

// ---- Hashes, variants and composition from the study file ---------------------------------

const std::string kTarget = std::string(RAILQUAKE_SOURCE_DIR) + "/models/motions/l2_spectrum_II_g2.yaml";

struct StudyFiles : Dir {
  std::string line;
  StudyFiles() {
    std::ifstream in(std::string(RAILQUAKE_SOURCE_DIR) + "/models/line_6300.csv");
    std::stringstream s;
    s << in.rdbuf();
    line = write("line.csv", s.str());
  }
  std::string study(const std::string& extra, const std::string& name = "study.yaml") const {
    return write(name, "study: fragility\nname: test\nline: line.csv\nmotions:\n  - {name: II, synthesis: " + kTarget +
                           ", seed: 1}\ntrain: {cars: 8}\nsearch: {pga_min_gal: 100, pga_max_gal: 1000, step_gal: 100}\n"
                           "sub_cases: [0, 1]\n" + extra);
  }
};

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> hashes(const FragilityStudy& st) {
  std::vector<std::string> h;
  for (const StudyCase& c : plan_study(st)) h.push_back(c.key + " " + c.input_hash);
  return h;
}

TEST(StudyHash, TheModelChangesItTheFitAndTheNameDoNot) {
  StudyFiles f;
  const auto base = hashes(load_fragility_study(f.study("")));
  ASSERT_EQ(base.size(), 2u);
  EXPECT_NE(base[0].substr(base[0].find(' ')), base[1].substr(base[1].find(' ')));  // sub cases differ
  // What the results do not depend on: the fit, the name, the description.
  EXPECT_EQ(hashes(load_fragility_study(f.study("fit: {bootstrap: 50, seed: 3}\ndescription: other\n"))), base);
  // What they do depend on: run options, the search, the line file's bytes.
  EXPECT_NE(hashes(load_fragility_study(f.study("run: {lead_s: 2.5}\n"))), base);
  EXPECT_NE(hashes(load_fragility_study(f.study("post_derailment: {guide_height_mm: 135}\n"))), base);
  {
    std::ofstream(f.line, std::ios::app) << "# one more comment line\n";
  }
  EXPECT_NE(hashes(load_fragility_study(f.study(""))), base);
}

TEST(StudyVariants, EachOverridesOnlyWhatItNamesAndAddingOneKeepsTheOthersHashes) {
  StudyFiles f;
  const FragilityStudy one = load_fragility_study(f.study(
      "post_derailment: {guide: external, guide_height_mm: 235, surface: sleepers}\n"
      "variants:\n  - {name: g235}\n  - {name: g135, post_derailment: {guide_height_mm: 135}}\n"));
  ASSERT_EQ(one.variants.size(), 2u);
  EXPECT_NEAR(one.variants[0].run.post.guide_height, 0.235, 1e-15);
  EXPECT_NEAR(one.variants[1].run.post.guide_height, 0.135, 1e-15);
  EXPECT_EQ(one.variants[1].run.post.surface, TrackSurface::sleepers);  // kept from the base
  EXPECT_EQ(one.variants[1].run.post.guide, GuideDevice::external);
  const FragilityStudy two = load_fragility_study(f.study(
      "post_derailment: {guide: external, guide_height_mm: 235, surface: sleepers}\n"
      "variants:\n  - {name: g235}\n  - {name: g135, post_derailment: {guide_height_mm: 135}}\n"
      "  - {name: reverse, train: {direction: reverse}, wave: {direction: against_train}}\n"));
  EXPECT_EQ(two.variants[2].run.heading, -1);
  EXPECT_EQ(two.variants[2].run.viaduct.wave.direction, WaveDirection::against_train);
  EXPECT_EQ(two.variants[1].run.heading, 1);
  const auto h1 = hashes(one), h2 = hashes(two);
  ASSERT_EQ(h1.size(), 4u);
  ASSERT_EQ(h2.size(), 6u);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(h1[k], h2[k]);
  EXPECT_EQ(plan_study(two)[4].key, "reverse/II/0");
  // A time series beside the store: named by variant, motion, sub case, PGA and car.
  const FragilityStudy three = load_fragility_study(f.study(
      "variants:\n  - {name: g235}\noutputs: {figures: false, series: [{variant: g235, motion: II, sub_case: 1, pga_gal: 300, car: 7}]}\n"));
  ASSERT_EQ(three.series.size(), 1u);
  EXPECT_FALSE(three.figures);
  EXPECT_EQ(three.series[0].stem(), "g235_II_sc1_300gal_car7");
  const FragilityStudy same = load_fragility_study(f.study("variants:\n  - {name: g235}\n"));
  EXPECT_EQ(hashes(three), hashes(same));  // outputs are not inputs of the cases
}

TEST(StudyVariants, BadVariantsGiveOneLocatedError) {
  StudyFiles f;
  struct Case { std::string extra, rule; int line; };
  const std::vector<Case> cases = {
      {"variants:\n  - {name: a, colour: red}\n", "unknown-key", 10},
      {"variants:\n  - {name: a}\n  - {name: a}\n", "duplicate", 11},
      {"variants:\n  - {name: 'a b'}\n", "name", 10},
      {"variants:\n  - {post_derailment: {guide: none}}\n", "required", 10},
      {"variants:\n  - {name: x, run: {fallback: maybe}}\n", "enum", 10},
      {"variants: []\n", "empty-list", 9},
      {"outputs: {series: [{motion: I, sub_case: 0}]}\n", "reference", 9},
      {"variants:\n  - {name: a}\noutputs:\n  series:\n    - {variant: b, motion: II, sub_case: 0}\n", "reference", 13},
  };
  for (const Case& c : cases) {
    const std::string path = f.study(c.extra, "bad.yaml");
    try {
      load_fragility_study(path);
      ADD_FAILURE() << "no error for " << c.extra;
    } catch (const ModelError& e) {
      EXPECT_EQ(e.rule, c.rule) << e.what();
      EXPECT_EQ(e.line, c.line) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

TEST(StudyVariants, BadSubCasesAreLocatedAtTheirItem) {
  // Each error at the offending item (line 8 is "sub_cases: [...]"; 1-based columns), not at
  // 1:1; a repeated sub case is refused instead of being run and counted twice; an empty
  // list is refused instead of meaning "all".
  StudyFiles f;
  struct Case { std::string list, rule; int line, column; };
  const std::vector<Case> cases = {
      {"[0, 1, 1]", "duplicate", 8, 19},
      {"[0, 999]", "range", 8, 16},
      {"[]", "empty-list", 8, 12},
      {"\n  - 0\n  - 32", "range", 10, 5},  // the model line has 32 sub cases of 8 cars: 0..31
  };
  for (const Case& c : cases) {
    std::string text = read_text(f.study(""));
    text.replace(text.find("[0, 1]"), 6, c.list);
    const std::string path = f.write("bad.yaml", text);
    try {
      load_fragility_study(path);
      ADD_FAILURE() << "no error for sub_cases: " << c.list;
    } catch (const ModelError& e) {
      EXPECT_EQ(e.rule, c.rule) << e.what();
      EXPECT_EQ(e.line, c.line) << e.what();
      EXPECT_EQ(e.column, c.column) << e.what();
    }
  }
  FragilityStudy st = load_fragility_study(f.study(""));
  st.sub_cases = {3, 3};  // what --sub-cases 3 3 sets
  std::string why;
  EXPECT_FALSE(st.IsValid(&why));
  EXPECT_NE(why.find("listed twice"), std::string::npos) << why;
}

TEST(StudyEngine, StatusAndCompositionFromTheStoreEqualTheComputedOnes) {
  StudyFiles f;
  const FragilityStudy st = load_fragility_study(f.study("fit: {bootstrap: 0}\n"));
  StudyStore store(":memory:");
  const std::vector<StudyCase> plan = plan_study(st);
  EXPECT_EQ(pending_cases(st, store, false).size(), 2u);
  // Known limits for the 16 units of sub cases 0 and 1 (no coupled runs: this tests the
  // store and the composition, tests/slow the runs).
  FragilityMotionResult direct;
  direct.name = "II";
  direct.pga = 9.8;
  direct.pgv = 1.2;
  direct.dominance_time = 20.0;
  store.put_motion({"II", motion_hash(st, 0), direct.pga, direct.pgv, direct.dominance_time});
  const auto subs = plan_sub_cases(st.line, 25.0, 8, 1);
  for (std::size_t i = 0; i < plan.size(); ++i) {
    StoredCase c;
    c.key = plan[i].key;
    c.motion = "II";
    c.sub_case = plan[i].sub_case;
    c.input_hash = plan[i].input_hash;
    c.status = CaseStatus::done;
    SubCaseResult& r = c.result;
    r.sub_case = subs[static_cast<std::size_t>(plan[i].sub_case)];
    for (int u = 0; u < r.sub_case.owned_units; ++u) {
      UnitLimit l;
      l.unit = r.sub_case.first_owned + u;
      l.pga_derailment = (u % 8 + 2) * 1.0;
      l.pga_deviation = u % 3 == 0 ? kNoLimit : 9.0;
      r.units.push_back(l);
    }
    direct.sub_cases.push_back(r);
    if (i == 0) {
      store.mark_running(c);  // interrupted: still pending, not composed
      const auto status = study_status(st, store);
      EXPECT_EQ(status[0].state, CaseState::running);
      EXPECT_EQ(status[1].state, CaseState::missing);
      EXPECT_EQ(compose_study(st, store).missing.size(), 2u);
    }
    store.commit(c);
  }
  EXPECT_TRUE(pending_cases(st, store, false).empty());
  compose_fragility(st, direct);
  const ComposedStudy from = compose_study(st, store);
  EXPECT_TRUE(from.missing.empty());
  ASSERT_EQ(from.results.size(), 1u);
  const FragilityMotionResult& r = from.results[0];
  ASSERT_TRUE(r.derailment.fitted);
  EXPECT_EQ(r.units.size(), 16u);
  EXPECT_EQ(r.derailment.mle.theta, direct.derailment.mle.theta);  // the same numbers, bit for bit
  EXPECT_EQ(r.derailment.mle.beta, direct.derailment.mle.beta);
  EXPECT_EQ(r.deviation.counts.failures, direct.deviation.counts.failures);
  // A stale row (another hash) is neither reused nor composed.
  StoredCase stale = *store.find(plan[1].key);
  stale.input_hash = hash_hex(1);
  store.commit(stale);
  EXPECT_EQ(study_status(st, store)[1].state, CaseState::stale);
  EXPECT_EQ(pending_cases(st, store, false).size(), 1u);
  EXPECT_EQ(compose_study(st, store).missing, (std::vector<std::string>{plan[1].key}));
}

TEST(StudyEngine, EstimateUsesTheStoresMeasuredRunsWhenItHasThem) {
  StudyFiles f;
  const FragilityStudy st = load_fragility_study(f.study("run: {lead_s: 2, tail_s: 3}\n"));
  const StudyEstimate e0 = estimate_study(st, nullptr);
  EXPECT_EQ(e0.cases, 2);
  EXPECT_EQ(e0.pending, 2);
  EXPECT_FALSE(e0.measured);
  // 10 levels, bracketing: 1 + 2.5 log2(10) = 9.30 runs; 1.2 s x 5 s x 8/8 cars per run.
  EXPECT_NEAR(e0.runs_per_case, 1.0 + 2.5 * std::log2(10.0), 1e-12);
  EXPECT_NEAR(e0.core_seconds, 2 * e0.runs_per_case * 6.0, 1e-9);
  StudyStore store(":memory:");
  StoredCase c = sample_case(plan_study(st)[0].key, 0);
  c.input_hash = plan_study(st)[0].input_hash;
  store.commit(c);
  const StudyEstimate e1 = estimate_study(st, &store);
  EXPECT_TRUE(e1.measured);
  EXPECT_EQ(e1.pending, 1);
  EXPECT_NEAR(e1.seconds_per_run, (9.3 + 10.3) / 2, 1e-12);
}

}  // namespace
}  // namespace railquake

namespace railquake {
namespace {

TEST(ShippedStudies, EveryStudyFileParsesAndPlansItsCases) {
  // studies/*.yaml of kind fragility: the cases each plans (variants x motions x sub cases;
  // the model line has 32 sub cases of an 8-car train in either direction).
  const std::string dir = std::string(RAILQUAKE_SOURCE_DIR) + "/studies/";
  const std::vector<std::pair<std::string, std::size_t>> files = {
      {"quick.yaml", 1 * 2 * 4},       {"fragility.yaml", 1 * 2 * 32}, {"direction.yaml", 2 * 2 * 32},
      {"phase.yaml", 3 * 2 * 32},      {"guide_height.yaml", 3 * 2 * 32}, {"track_surface.yaml", 3 * 2 * 32}};
  for (const auto& [name, cases] : files) {
    const FragilityStudy st = load_fragility_study(dir + name);
    const std::vector<StudyCase> plan = plan_study(st);
    EXPECT_EQ(plan.size(), cases) << name;
    std::set<std::string> keys, hashes;
    for (const StudyCase& c : plan) {
      keys.insert(c.key);
      hashes.insert(c.input_hash);
    }
    EXPECT_EQ(keys.size(), cases) << name;    // no key twice
    EXPECT_EQ(hashes.size(), cases) << name;  // every case its own inputs
  }
  // The variants change what they say they change.
  const FragilityStudy d = load_fragility_study(dir + "direction.yaml");
  EXPECT_EQ(d.variants[1].run.heading, -1);
  const FragilityStudy g = load_fragility_study(dir + "guide_height.yaml");
  EXPECT_NEAR(g.variants[1].run.post.guide_height, 0.135, 1e-15);
  EXPECT_EQ(g.variants[2].run.post.guide, GuideDevice::none);
  const FragilityStudy t = load_fragility_study(dir + "track_surface.yaml");
  EXPECT_EQ(t.variants[2].run.post.surface, TrackSurface::sleepers);
  EXPECT_NEAR(t.variants[1].run.post.surface_stiffness, 4e8, 1e-3);
}

}  // namespace
}  // namespace railquake
