// The fragility study (study/pga_limit.h, study/fragility_study.h): the sub-case plan along
// the line, counting PGA_L into fragility counts, composition and fits from known limits
// (a lognormal sample of 252 units recovered within its sampling error), the unit bootstrap's
// determinism, and the study file's strict schema (file:line:column and rule).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <unistd.h>

#include "railquake/io/model_file.h"
#include "railquake/io/line_file.h"
#include "railquake/study/fragility_study.h"
#include "structure_support.h"

namespace railquake {
namespace {

namespace fs = std::filesystem;

TEST(SubCases, EightCarTrainCoversEightUnitsEachUnitOnce) {
  // 21 blocks with girders: 20 * 32 + 24 = 664 m = 26 units of 25 m: sub cases of 8, 8, 8
  // and a last one of 2 units, moved back to end at the line's end.
  const Line line = testing::uniform_line(21, true);
  ASSERT_EQ(num_units(line, 25.0), 26);
  for (int heading : {1, -1}) {
    const std::vector<SubCase> plan = plan_sub_cases(line, 25.0, 8, heading);
    ASSERT_EQ(plan.size(), 4u);
    std::vector<int> owned(26, 0);
    for (const SubCase& s : plan) {
      ASSERT_EQ(s.car_unit.size(), 8u);
      for (int u = s.first_owned; u < s.first_owned + s.owned_units; ++u) ++owned[static_cast<std::size_t>(u)];
      // Every owned unit has a car over it; the front car is over the unit furthest along.
      for (int u = s.first_owned; u < s.first_owned + s.owned_units; ++u)
        EXPECT_NE(std::find(s.car_unit.begin(), s.car_unit.end(), u), s.car_unit.end());
      const int front = s.car_unit.front();
      EXPECT_EQ(front, heading > 0 ? s.first_unit + 7 : s.first_unit);
      EXPECT_DOUBLE_EQ(s.x_front_at_dominance, (front + 0.5) * 25.0);
      // Consecutive cars one unit apart, against the running direction.
      for (std::size_t k = 1; k < 8; ++k) EXPECT_EQ(s.car_unit[k], s.car_unit[k - 1] - heading);
    }
    for (int u = 0; u < 26; ++u) EXPECT_EQ(owned[static_cast<std::size_t>(u)], 1) << u;
    EXPECT_EQ(plan.back().first_unit, 18);
    EXPECT_EQ(plan.back().first_owned, 24);
  }
  EXPECT_THROW(plan_sub_cases(testing::uniform_line(2, false), 25.0, 8, 1), std::invalid_argument);
}

TEST(SubCases, PreRunAndPostRunSectionsAreNotEvaluated) {
  // The model line: PRE 0-200 m, the line proper 200-6496 m, POST 6496-6696 m. Units start
  // at 200 m: floor(6296 / 25) = 251 units, 32 sub cases (31 of 8 and a last of 3).
  const Line line = load_line(std::string(RAILQUAKE_SOURCE_DIR) + "/models/line_6300.csv");
  EXPECT_DOUBLE_EQ(evaluation_start(line), 200.0);
  EXPECT_DOUBLE_EQ(evaluation_end(line), 6496.0);
  EXPECT_EQ(num_units(line, 25.0), 251);
  const std::vector<SubCase> plan = plan_sub_cases(line, 25.0, 8, 1);
  ASSERT_EQ(plan.size(), 32u);
  EXPECT_DOUBLE_EQ(unit_centre(line, 0, 25.0), 212.5);
  EXPECT_DOUBLE_EQ(plan[0].x_front_at_dominance, 200.0 + 7.5 * 25.0);
  EXPECT_EQ(plan.back().owned_units, 3);
  EXPECT_LE(unit_centre(line, plan.back().car_unit.front(), 25.0) + 12.5, 6496.0);
}

TEST(FragilityCounting, ShareOfUnitsAtOrBelowEachLevel) {
  std::vector<UnitLimit> u(5);
  u[0].pga_derailment = 2.0;
  u[1].pga_derailment = 3.0;
  u[2].pga_derailment = 3.0;
  u[3].pga_derailment = kNoLimit;
  u[4].failed = true;  // left out of n
  u[0].pga_deviation = 4.0;
  const FragilityCounts c = count_limits(u, {1.0, 2.0, 3.0, 4.0}, false);
  EXPECT_EQ(c.cases, (std::vector<int>{4, 4, 4, 4}));
  EXPECT_EQ(c.failures, (std::vector<int>{0, 1, 3, 3}));
  const FragilityCounts d = count_limits(u, {1.0, 2.0, 3.0, 4.0}, true);
  EXPECT_EQ(d.failures, (std::vector<int>{0, 0, 0, 1}));
}

// A unit with a derailment limit but no deviation one counts for derailment only.
TEST(FragilityCounting, AUnitWithoutADeviationResultCountsForDerailmentOnly) {
  std::vector<UnitLimit> u(3);
  u[0].pga_derailment = 2.0;
  u[0].pga_deviation = 3.0;
  u[1].pga_derailment = 2.0;
  u[1].deviation_failed = true;
  u[2].failed = true;
  const FragilityCounts c = count_limits(u, {2.0, 3.0}, false);
  EXPECT_EQ(c.cases, (std::vector<int>{2, 2}));
  EXPECT_EQ(c.failures, (std::vector<int>{2, 2}));
  const FragilityCounts d = count_limits(u, {2.0, 3.0}, true);
  EXPECT_EQ(d.cases, (std::vector<int>{1, 1}));
  EXPECT_EQ(d.failures, (std::vector<int>{0, 1}));
  EXPECT_EQ(u[1].failure_code(), 2);
  EXPECT_EQ(u[2].failure_code(), 1);
  UnitLimit back;
  back.set_failure_code(2);
  EXPECT_TRUE(back.deviation_failed);
  EXPECT_FALSE(back.failed);
}

// One run's verdicts in the search (settle_unit). A verdict that happened settles its level
// even if the run failed afterwards (a derailment is never taken back); "did not happen" needs
// a complete run. Levels are indices; brackets not containing m are left alone.
TEST(PgaSearchStep, AFailedRunSettlesWhatHappenedBeforeItStopped) {
  const int K = 15;
  auto fresh = [&] { return std::pair<PgaBracket, PgaBracket>{{-1, K}, {-1, K}}; };
  {  // complete, nothing happened: both brackets rise
    auto [der, dev] = fresh();
    UnitLimit u;
    EXPECT_FALSE(settle_unit(der, dev, u, 7, true, false, false));
    EXPECT_EQ(der.lo, 7);
    EXPECT_EQ(dev.lo, 7);
    EXPECT_FALSE(u.failed || u.deviation_failed);
  }
  {  // failed after the car derailed, not deviated: derailment settled, deviation unknown
    auto [der, dev] = fresh();
    UnitLimit u;
    EXPECT_TRUE(settle_unit(der, dev, u, 14, false, true, false));
    EXPECT_EQ(der.hi, 14);
    EXPECT_EQ(dev.hi, K);
    EXPECT_FALSE(u.failed);
    EXPECT_TRUE(u.deviation_failed);
    // A later complete run at another level leaves the deviation unknown (it is not searched).
    EXPECT_FALSE(settle_unit(der, dev, u, 6, true, false, false));
    EXPECT_EQ(der.lo, 6);
    EXPECT_EQ(dev.lo, -1);
  }
  {  // failed after the car derailed and deviated: both settled, nothing unknown
    auto [der, dev] = fresh();
    UnitLimit u;
    EXPECT_FALSE(settle_unit(der, dev, u, 14, false, true, true));
    EXPECT_EQ(der.hi, 14);
    EXPECT_EQ(dev.hi, 14);
    EXPECT_FALSE(u.failed || u.deviation_failed);
  }
  {  // failed before the car derailed: no result for the unit
    auto [der, dev] = fresh();
    UnitLimit u;
    EXPECT_TRUE(settle_unit(der, dev, u, 14, false, false, false));
    EXPECT_TRUE(u.failed);
    EXPECT_EQ(der.lo, -1);
    EXPECT_EQ(der.hi, K);
  }
  {  // a failed run at a level outside both brackets changes nothing
    PgaBracket der{3, 5}, dev{8, 10};
    UnitLimit u;
    EXPECT_FALSE(settle_unit(der, dev, u, 12, false, false, false));
    EXPECT_EQ(der.lo, 3);
    EXPECT_EQ(der.hi, 5);
    EXPECT_EQ(dev.lo, 8);
    EXPECT_EQ(dev.hi, 10);
    EXPECT_FALSE(u.failed || u.deviation_failed);
  }
}

// 252 units whose limits are a lognormal sample (median 4 m/s2, zeta 0.35) rounded up to the
// 50 gal grid, as a search would report them; deviation at 1.6 x the derailment limit.
FragilityMotionResult synthetic_result(const FragilityStudy& st, std::uint64_t seed) {
  FragilityMotionResult r;
  r.name = "synthetic";
  r.pga = 4.0;
  r.pgv = 0.6;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z(0.0, 1.0);
  SubCaseResult sc;
  for (int k = 0; k < 252; ++k) {
    UnitLimit u;
    u.unit = k;
    const double x = 4.0 * std::exp(0.35 * z(rng));
    auto on_grid = [&](double v) {
      const double k_level = std::ceil((v - st.search.pga_min) / st.search.step - 1e-9);
      const double l = st.search.level(static_cast<int>(std::max(0.0, k_level)));
      return l > st.search.pga_max + 1e-9 ? kNoLimit : l;
    };
    u.pga_derailment = on_grid(x);
    u.pga_deviation = on_grid(1.6 * x);
    sc.units.push_back(u);
  }
  r.sub_cases.push_back(sc);
  return r;
}

TEST(FragilityCompose, RecoversAKnownCurveWithinItsSamplingError) {
  // The maximum-likelihood median of 252 lognormal units has a standard error of about
  // zeta / sqrt(252) = 2.2 % (in log), zeta about zeta / sqrt(2 * 252) = 4.5 %; rounding up
  // to the 50 gal grid biases the median up by ~ half a step (0.25 / 4 = 6 %). Tolerances:
  // median within 12 %, zeta within 20 %, both 95 % intervals containing the estimate, the
  // joint fit not crossing (deviation median above derailment's), PGV = PGA x pgv/pga.
  FragilityStudy st;
  st.bootstrap_samples = 100;
  FragilityMotionResult r = synthetic_result(st, 3);
  compose_fragility(st, r);
  ASSERT_TRUE(r.derailment.fitted) << r.derailment.message;
  ASSERT_TRUE(r.deviation.fitted) << r.deviation.message;
  EXPECT_NEAR(r.derailment.mle.theta, 4.0, 0.12 * 4.0);
  EXPECT_NEAR(r.derailment.mle.beta, 0.35, 0.2 * 0.35);
  EXPECT_NEAR(r.deviation.mle.theta, 6.4, 0.12 * 6.4);
  EXPECT_LT(r.derailment.mle.theta_boot_low, r.derailment.mle.theta);
  EXPECT_GT(r.derailment.mle.theta_boot_high, r.derailment.mle.theta);
  EXPECT_LT(r.derailment.mle.theta_low, r.derailment.mle.theta);
  EXPECT_GT(r.derailment.lsq.r_squared, 0.95);
  EXPECT_GT(r.deviation.joint.theta, r.derailment.joint.theta);
  EXPECT_DOUBLE_EQ(r.derailment.joint.beta, r.deviation.joint.beta);
  EXPECT_NEAR(r.derailment.median_pgv, r.derailment.mle.theta * 0.15, 1e-12);
  // Same seed, same intervals (the bootstrap is deterministic).
  FragilityMotionResult again = synthetic_result(st, 3);
  compose_fragility(st, again);
  EXPECT_EQ(again.derailment.mle.theta_boot_low, r.derailment.mle.theta_boot_low);
  EXPECT_EQ(again.deviation.mle.beta_boot_high, r.deviation.mle.beta_boot_high);
  // The outputs carry the numbers.
  const std::vector<FragilityMotionResult> all{r};
  EXPECT_NE(fragility_json(st, all, 1.0, 1).find("\"mle_gal\""), std::string::npos);
  EXPECT_NE(fragility_counts_csv(all).find("synthetic,derailment,"), std::string::npos);
}

TEST(FragilityCompose, NoFailuresIsReportedNotFitted) {
  FragilityStudy st;
  FragilityMotionResult r;
  SubCaseResult sc;
  for (int k = 0; k < 10; ++k) {
    UnitLimit u;
    u.unit = k;
    sc.units.push_back(u);  // no limit up to pga_max
  }
  r.sub_cases.push_back(sc);
  compose_fragility(st, r);
  EXPECT_FALSE(r.derailment.fitted);
  EXPECT_NE(r.derailment.message.find("no unit fails"), std::string::npos);
}

// ---- The study file ---------------------------------------------------------------------

struct TempDir {
  fs::path dir = fs::temp_directory_path() / ("railquake_fragility_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(dir); }
  ~TempDir() { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
};

const std::string kLine = std::string(RAILQUAKE_SOURCE_DIR) + "/models/line_6300.csv";
const std::string kTarget = std::string(RAILQUAKE_SOURCE_DIR) + "/models/motions/l2_spectrum_II_g2.yaml";

std::string study_text(const std::string& extra = "") {
  return "study: fragility\nline: " + kLine + "\nmotions:\n  - {name: II, synthesis: " + kTarget +
         ", seed: 1}\ntrain: {cars: 8, speed_kmh: 270, direction: reverse}\n"
         "post_derailment: {guide: internal, guide_height_mm: 135, surface: sleepers, surface_stiffness_kn_mm: 400}\n"
         "search: {method: stepwise, pga_min_gal: 100, pga_max_gal: 1000, step_gal: 25}\n" +
         extra;
}

TEST(FragilityStudyFile, ReadsEverySection) {
  TempDir t;
  const FragilityStudy st = load_fragility_study(t.write("ok.yaml", study_text("sub_cases: [0, 31]\nfit: {bootstrap: 20, seed: 9}\n")));
  EXPECT_EQ(st.motions.size(), 1u);
  EXPECT_EQ(st.run.heading, -1);
  EXPECT_NEAR(st.run.speed, 75.0, 1e-12);
  EXPECT_EQ(st.run.post.guide, GuideDevice::internal);
  EXPECT_NEAR(st.run.post.guide_height, 0.135, 1e-15);
  EXPECT_EQ(st.run.post.surface, TrackSurface::sleepers);
  EXPECT_NEAR(st.run.post.surface_stiffness, 4e8, 1e-3);
  EXPECT_EQ(st.search.method, PgaSearch::stepwise);
  EXPECT_NEAR(st.search.step, 0.25, 1e-15);
  EXPECT_EQ(st.search.num_levels(), 37);
  EXPECT_EQ(st.sub_cases, (std::vector<int>{0, 31}));
  EXPECT_EQ(st.bootstrap_samples, 20);
  EXPECT_EQ(st.seed, 9u);
  EXPECT_EQ(st.run.rail_window_margin, 0.0);  // rail beams, if chosen, over the whole section
}

TEST(FragilityStudyFile, ReadsTheRailWindow) {
  TempDir t;
  // post_derailment follows the deck: off with rail beams (CoupledRunOptions::IsValid).
  std::string text = study_text("rails: {model: beam, window_margin_m: 25, window_block_m: 7.5}\n");
  text.replace(text.find("post_derailment: {"), std::string("post_derailment: {").size(), "post_derailment: {enabled: false, ");
  const FragilityStudy st = load_fragility_study(t.write("window.yaml", text));
  EXPECT_EQ(st.run.rails, RailModel::beam);
  EXPECT_EQ(st.run.rail_window_margin, 25.0);
  EXPECT_EQ(st.run.rail_window_block, 7.5);
  EXPECT_FALSE(st.run.rail_error_test);  // the default: the rail DOFs out of IDA's error test
  text.replace(text.find("window_block_m: 7.5"), std::string("window_block_m: 7.5").size(),
               "window_block_m: 7.5, error_test: true");
  EXPECT_TRUE(load_fragility_study(t.write("tested.yaml", text)).run.rail_error_test);
}

TEST(FragilityStudyFile, BadInputGivesOneLocatedError) {
  TempDir t;
  struct Case { std::string extra, rule; int line; };
  const std::vector<Case> cases = {
      {"colour: red\n", "unknown-key", 8},
      {"run: {lead_s: -1}\n", "non-negative", 8},
      {"rails: {model: ballast}\n", "enum", 8},
      {"rails: {model: deck, window_margin_m: 20}\n", "rule", 8},
      {"rails: {model: beam, window_margin_m: -1}\n", "non-negative", 8},
      {"rails: {model: beam, window_block_m: 0}\n", "positive", 8},
      {"rails: {model: deck, error_test: true}\n", "rule", 8},
      {"rails: {model: beam, error_test: maybe}\n", "type", 8},
      // Located at the item since issue 16 (it was the whole file, 1:1).
      {"sub_cases: [40]\n", "range", 8},
      {"sub_cases: [3, 3]\n", "duplicate", 8},
      {"sub_cases: []\n", "empty-list", 8},
  };
  for (const Case& c : cases) {
    const std::string path = t.write("bad.yaml", study_text(c.extra));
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

}  // namespace
}  // namespace railquake
