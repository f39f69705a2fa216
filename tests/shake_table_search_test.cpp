// The shake-table search (issue 15) on fake cases (an injected run function: which
// amplitudes derail is given, so the expected bracket is known exactly), its outputs, and
// the study file's search options.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <functional>
#include <string>

#include "cli_support.h"
#include "railquake/io/model_file.h"
#include "railquake/study/shake_table.h"
#include "railquake/study/shake_table_file.h"

namespace railquake {
namespace {

ShakeTableStudy study() {
  ShakeTableStudy s;
  s.amplitude_min = 0.0;
  s.amplitude_max = 0.30;
  s.sweep_points = 8;  // 0, 42.9, 85.7, 128.6, 171.4, 214.3, 257.1, 300 mm
  s.resolution = 0.001;
  return s;
}

// A fake case: derails where `derails(a)`, fails where `fails(a)`.
ShakeTableRunner fake(std::function<bool(double)> derails, std::function<bool(double)> fails = {}) {
  return [=](double a) {
    ShakeTableRun r;
    r.amplitude = a;
    if (fails && fails(a)) {
      r.summary.reason = TerminationReason::solver_failure;
      r.summary.message = "fake failure";
      return r;
    }
    r.summary.reason = TerminationReason::completed;
    r.derailed = derails(a);
    if (r.derailed) {
      r.event.derailed = true;
      r.event.criterion = DerailmentCriterion::climb_over;
      r.event.mode = DerailmentMode::upper_centre_rolling;
      r.event.mechanism = DerailmentMode::flange_climb;
      r.event.time = 1.5;
      r.wheel = "car1.ws1.left";
    }
    return r;
  };
}

TEST(ShakeTableSearch, SweepIsEvenlySpacedWithExactEnds) {
  ShakeTableStudy s = study();
  s.amplitude_min = 0.01;
  const auto a = shake_table_sweep(s);
  ASSERT_EQ(a.size(), 8u);
  EXPECT_EQ(a.front(), 0.01);
  EXPECT_EQ(a.back(), 0.30);
  for (std::size_t k = 1; k < a.size(); ++k) EXPECT_NEAR(a[k] - a[k - 1], 0.29 / 7, 1e-15);
}

TEST(ShakeTableSearch, MonotoneThresholdIsBracketedToTheResolution) {
  const ShakeTableStudy s = study();
  const double threshold = 0.137;
  const ShakeTableLimit l = search_shake_table_limit(s, 0.0, 2.0, fake([&](double a) { return a >= threshold; }));
  ASSERT_EQ(l.status, ShakeTableLimit::Status::found) << l.message;
  EXPECT_FALSE(l.non_monotonic);
  EXPECT_GE(l.limit_amplitude, threshold);
  EXPECT_LT(l.safe_amplitude, threshold);
  EXPECT_LE(l.limit_amplitude - l.safe_amplitude, s.resolution);
  // 7 sweep runs (0 is not run) + 6 halvings of the 42.9 mm bracket (to 0.67 mm).
  EXPECT_EQ(l.runs.size(), 13u);
  EXPECT_EQ(l.criterion, DerailmentCriterion::climb_over);
  EXPECT_EQ(l.mechanism, DerailmentMode::flange_climb);
  EXPECT_EQ(l.mode, DerailmentMode::upper_centre_rolling);
}

TEST(ShakeTableSearch, SafeTopDoesNotHideADerailingMiddle) {
  // The bug of the first version: only the top amplitude was run, and a safe top meant "no
  // derailment". Here only 100-200 mm derails: the sweep finds 128.6 mm, the bisection the
  // lower edge in [85.7, 128.6] mm, and the safe amplitudes above are listed.
  const ShakeTableStudy s = study();
  const ShakeTableLimit l =
      search_shake_table_limit(s, 0.0, 1.0, fake([](double a) { return a >= 0.100 && a <= 0.200; }));
  ASSERT_EQ(l.status, ShakeTableLimit::Status::found) << l.message;
  EXPECT_GE(l.limit_amplitude, 0.100);
  EXPECT_LT(l.safe_amplitude, 0.100);
  EXPECT_LE(l.limit_amplitude - l.safe_amplitude, s.resolution);
  EXPECT_TRUE(l.non_monotonic);
  const auto sweep = shake_table_sweep(s);
  ASSERT_EQ(l.non_monotonic_amplitudes.size(), 3u);  // 214.3, 257.1, 300 mm
  EXPECT_EQ(l.non_monotonic_amplitudes[0], sweep[5]);
  EXPECT_EQ(l.non_monotonic_amplitudes[2], 0.30);
  // The outputs say so.
  const std::vector<ShakeTableLimit> all{l};
  const std::string csv = shake_table_csv(all);
  EXPECT_NE(csv.find(",criterion,mechanism,non_monotonic,non_monotonic_amplitudes_m\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",climb_over,flange_climb,1,0.2142857143;0.2571428571;0.3\n"), std::string::npos) << csv;
  const std::string json = shake_table_json(s, all);
  EXPECT_NE(json.find("\"non_monotonic\": true"), std::string::npos);
  EXPECT_NE(json.find("\"wheel\": \"car1.ws1.left\""), std::string::npos);
  const std::string runs = shake_table_runs_csv(all);
  std::size_t rows = 0;
  for (char c : runs) rows += c == '\n';
  EXPECT_EQ(rows, 1 + l.runs.size());
}

TEST(ShakeTableSearch, NothingDerailsIsNotUpToMax) {
  const ShakeTableLimit l = search_shake_table_limit(study(), 0.0, 1.0, fake([](double) { return false; }));
  EXPECT_EQ(l.status, ShakeTableLimit::Status::not_up_to_max);
  EXPECT_EQ(l.safe_amplitude, 0.30);
  EXPECT_EQ(l.runs.size(), 7u);
  EXPECT_FALSE(l.non_monotonic);
}

TEST(ShakeTableSearch, DerailingAtTheLowestSweepAmplitude) {
  ShakeTableStudy s = study();
  s.amplitude_min = 0.05;
  const ShakeTableLimit l = search_shake_table_limit(s, 0.0, 1.0, fake([](double) { return true; }));
  EXPECT_EQ(l.status, ShakeTableLimit::Status::derails_at_min);
  EXPECT_EQ(l.limit_amplitude, 0.05);
}

TEST(ShakeTableSearch, AFailureBelowTheBracketIsASolverFailureAboveOnlyANote) {
  const ShakeTableStudy s = study();
  const auto sweep = shake_table_sweep(s);
  auto at = [&](std::size_t k) { return [=](double a) { return a == sweep[k]; }; };
  auto derails = [](double a) { return a >= 0.15; };
  const ShakeTableLimit below = search_shake_table_limit(s, 0.0, 1.0, fake(derails, at(2)));
  EXPECT_EQ(below.status, ShakeTableLimit::Status::solver_failure);
  EXPECT_NE(below.message.find("fake failure"), std::string::npos) << below.message;
  const ShakeTableLimit above = search_shake_table_limit(s, 0.0, 1.0, fake(derails, at(6)));
  EXPECT_EQ(above.status, ShakeTableLimit::Status::found);
  EXPECT_NE(above.message.find("fake failure"), std::string::npos);
  EXPECT_FALSE(above.non_monotonic);  // a failure is not a safe amplitude
  // In the bisection: ends the search.
  const ShakeTableLimit mid = search_shake_table_limit(
      s, 0.0, 1.0, fake(derails, [&](double a) { return a > sweep[3] && a < sweep[4]; }));
  EXPECT_EQ(mid.status, ShakeTableLimit::Status::solver_failure);
}

TEST(ShakeTableSearch, SweepPointsAreValidated) {
  ShakeTableStudy s = study();
  s.frequencies_hz = {1.0};
  std::string why;
  EXPECT_TRUE(s.IsValid(&why)) << why;
  s.sweep_points = 1;
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("sweep_points"), std::string::npos) << why;
}

TEST(ShakeTableCase, TheCarClimbsOverAndTheRunSaysHow) {
  // 2 Hz, 120 mm (947 gal x 2), standing: a wheel rises over its flange height and its
  // derail switch fires (measured, Debug: climb-over of car1.ws1.left at 0.626 s, 20.6 mm
  // lateral, rise 144 mm). Before issue 15 the shake-table car had no switch and the 70 mm
  // lateral limit alone decided. The checks are qualitative (which criterion, the order of
  // the times, signs), not the measured numbers, which the contact's kinematics may move.
  ShakeTableStudy s;
  s.cycles = 6.0;
  s.ramp_cycles = 1.0;
  s.settle_time = 0.5;
  s.ida.rtol = 1e-4;
  s.ida.atol = 1e-7;
  s.ida.min_step = 1e-10;
  s.ida.max_steps = 400000;
  s.ida.error_test = ErrorTestScope::displacements_only;
  s.ida.max_order = 2;  // as studies/shake_table.yaml
  s.ida.event_location = false;
  const ShakeTableRun r = run_shake_table_case(s, 0.0, 2.0, 0.12);
  ASSERT_TRUE(r.summary.ok()) << r.summary.report();
  ASSERT_TRUE(r.derailed);
  EXPECT_EQ(r.event.criterion, DerailmentCriterion::climb_over);
  EXPECT_FALSE(r.wheel.empty());
  EXPECT_GT(r.max_rise, s.monitor.rise_limit);
  EXPECT_GT(r.time_above_flange, 0.0);
  EXPECT_GE(r.rise_exceeded_at, 0.0);
  EXPECT_LE(r.rise_exceeded_at, r.event.time);
  EXPECT_GT(r.max_body_roll, 0.0);
  EXPECT_GT(r.max_wheelset_roll, 0.0);
  EXPECT_GE(r.min_wheel_load, 0.0);
  // 15 mm: safe, every wheel keeps a load (on the car of issue 15, with its stops and bar,
  // 30 mm already lifts a wheel by 0.9 mm for an instant: safe, but not "never lifted").
  const ShakeTableRun safe = run_shake_table_case(s, 0.0, 2.0, 0.015);
  ASSERT_TRUE(safe.summary.ok()) << safe.summary.report();
  EXPECT_FALSE(safe.derailed);
  EXPECT_EQ(safe.event.criterion, DerailmentCriterion::none);
  EXPECT_GT(safe.min_wheel_load, 0.0);
  EXPECT_LT(safe.min_wheel_load, s.vehicle.static_wheel_load());
  EXPECT_LT(safe.max_rise, 0.0);  // never lifted
  EXPECT_EQ(safe.time_above_flange, 0.0);
}

std::string study_text(const std::string& search) {
  return "study: shake_table\nvehicle: " + std::string(RAILQUAKE_SOURCE_DIR) +
         "/models/vehicle_shinkansen.yaml\nspeeds_kmh: [0]\nfrequencies_hz: [1.0]\nsearch:\n" + search;
}

std::string error_of(const std::string& text) {
  try {
    parse_shake_table_study(text, "study.yaml");
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

TEST(ShakeTableStudyFile, ReadsSweepPoints) {
  const ShakeTableStudy s = parse_shake_table_study(study_text("  amplitude_max: 0.2\n  sweep_points: 5\n"), "study.yaml");
  EXPECT_EQ(s.sweep_points, 5);
  EXPECT_EQ(parse_shake_table_study(study_text("  amplitude_max: 0.2\n"), "study.yaml").sweep_points, 8);
}

TEST(ShakeTableStudyFile, BadSweepPointsGiveFileAndLine) {
  // Line 7 of the text: "  sweep_points: 1".
  const std::string one = error_of(study_text("  amplitude_max: 0.2\n  sweep_points: 1\n"));
  EXPECT_EQ(one.rfind("study.yaml:7:", 0), 0u) << one;
  EXPECT_NE(one.find("sweep_points"), std::string::npos) << one;
  const std::string frac = error_of(study_text("  sweep_points: 2.5\n"));
  EXPECT_EQ(frac.rfind("study.yaml:6:", 0), 0u) << frac;
  const std::string unknown = error_of(study_text("  sweep: 4\n"));
  EXPECT_EQ(unknown.rfind("study.yaml:6:", 0), 0u) << unknown;
  EXPECT_NE(unknown.find("sweep"), std::string::npos) << unknown;
}

TEST(ShakeTableStudyFile, AResolutionTooFineAndASpeedPastAnyTrainAreRefused) {
  // resolution 1e-300 never ended (the bisection halved for ever); 1e300 km/h ran and
  // reported "no derailment" (issue 16).
  const std::string fine = error_of(study_text("  amplitude_max: 0.2\n  resolution: 1.0e-300\n"));
  EXPECT_EQ(fine.rfind("study.yaml:7:", 0), 0u) << fine;
  EXPECT_NE(fine.find("resolution"), std::string::npos) << fine;
  std::string fast_text = study_text("  amplitude_max: 0.2\n");
  fast_text.replace(fast_text.find("speeds_kmh: [0]"), 15, "speeds_kmh: [1.0e300]");
  const std::string fast = error_of(fast_text);
  EXPECT_EQ(fast.rfind("study.yaml:3:", 0), 0u) << fast;
  EXPECT_NE(fast.find("1000 km/h"), std::string::npos) << fast;
}

TEST(ShakeTableSearch, ARowWithoutALimitWritesNoLimit) {
  // not_up_to_max has a safe amplitude and no limit: the CSV leaves the limit empty and the
  // JSON writes null, where both wrote 0, which reads as "derails at 0 mm".
  const ShakeTableLimit l = search_shake_table_limit(study(), 0.0, 1.0, fake([](double) { return false; }));
  const std::string csv = shake_table_csv({l});
  const std::string row = csv.substr(csv.find('\n') + 1);
  EXPECT_EQ(row.rfind("0,1,no_derailment_up_to_max,,0.3,,", 0), 0u) << row;
  const std::string json = shake_table_json(study(), {l});
  EXPECT_NE(json.find("\"limit_amplitude_m\": null"), std::string::npos) << json;
  EXPECT_EQ(json.find("\"safe_amplitude_m\": null"), std::string::npos) << json;
}

TEST(ShakeTableStudyFile, TheShippedStudyReads) {
  const ShakeTableStudy s = load_shake_table_study(std::string(RAILQUAKE_SOURCE_DIR) + "/studies/shake_table.yaml");
  EXPECT_EQ(s.sweep_points, 8);
  EXPECT_EQ(s.amplitude_max, 0.30);
}

class ShakeTableCli : public testing::CliFixture {};

TEST_F(ShakeTableCli, WritesLimitsRunsAndJsonWhole) {
  // One frequency, sweep 0 and 120 mm (2 Hz: 120 mm derails, see ShakeTableCase), one
  // bisection step at 60 mm (safe: the 10-cycle study's 2 Hz limit is 85 mm): 2 runs.
  // Three result files, no temp file left behind.
  const std::filesystem::path study = dir_ / "study.yaml", out = dir_ / "out";
  std::ofstream(study) << "study: shake_table\nvehicle: " << RAILQUAKE_SOURCE_DIR
                       << "/models/vehicle_shinkansen.yaml\nspeeds_kmh: [0]\nfrequencies_hz: [2.0]\n"
                          "input: {cycles: 6, ramp_cycles: 1, settle_time: 0.5}\n"
                          "search: {amplitude_max: 0.12, resolution: 0.06, sweep_points: 2}\n"
                          "ida: {max_order: 2, event_location: false}\n";
  const testing::CliResult r = run("shake-table '" + study.string() + "' --out '" + out.string() + "' --jobs 1 --no-plot");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("climb_over"), std::string::npos) << r.out;
  const std::string limits = testing::read_file(out / "shake_table.csv");
  EXPECT_NE(limits.find("0,2,found,0.12,0.06,"), std::string::npos) << limits;
  const std::string runs = testing::read_file(out / "shake_table_runs.csv");
  EXPECT_EQ(std::count(runs.begin(), runs.end(), '\n'), 3) << runs;
  EXPECT_NE(runs.find("0,2,0.06,1,0,none,"), std::string::npos) << runs;
  const std::string json = testing::read_file(out / "shake_table.json");
  EXPECT_EQ(json.rfind("}\n"), json.size() - 2);  // whole
  for (const auto& e : std::filesystem::directory_iterator(out))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
}

}  // namespace
}  // namespace railquake
