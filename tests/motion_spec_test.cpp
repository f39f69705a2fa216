// A recorded ground motion as a model's time function ({motion: {...}}): a linear oscillator
// on a support moved by the record's displacement has the relative peak of the record's
// response spectrum (an end-to-end check of the reader, the exact integrals, IDA and the
// spectrum solver against each other); the delay shifts the input exactly; bad motion
// sections give one located error.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "railquake/integrators/ida.h"
#include "railquake/io/model_file.h"
#include "railquake/io/motion_spec.h"
#include "railquake/seismic/response_spectrum.h"
#include "railquake/seismic/time_function.h"
#include "railquake/system/assembler.h"
#include "test_support.h"

namespace railquake {
namespace {

// Parsed as if it lived in models/, so that relative paths resolve from there.
std::string model_path() { return std::string(RAILQUAKE_SOURCE_DIR) + "/models/motion_test.yaml"; }
const char* const kRecord = "../tests/data/records/elcentro_1940_ns_chopra.AT2";

std::string oscillator_model(const std::string& motion, double period, double zeta, double t_end) {
  const double w = 2.0 * std::numbers::pi / period;
  return "name: oscillator\n"
         "dofs: [{name: m}]\n"
         "components:\n"
         "  - {type: point_mass, dof: m, mass: 1.0, gravity: 0}\n"
         "  - {type: spring_damper, a: m, b: {ground: " + motion + "}, stiffness: " +
         std::to_string(w * w) + ", damping: " + std::to_string(2.0 * zeta * w) + "}\n"
         "integrator: {method: ida, t_end: " + std::to_string(t_end) + ", output_interval: 0.001,\n"
         "  ida: {rtol: 1.0e-9, atol: 1.0e-11, max_order: 5}}\n"
         "static_start: false\n";
}

// m x'' + c (x' - u_g') + k (x - u_g) = 0 is the spectrum's oscillator in u = x - u_g, so
// max |x - u_g| over the run is SD(T, zeta). Tolerance 2e-4: IDA at rtol 1e-9 is ~1e-7, the
// 1 ms output grid misses the peak by at most 1 - cos(pi 0.001 / T) = 2e-5 at T = 0.5 s, the
// spectrum's own peak interpolation 3e-6; the run ends with the record (no free vibration:
// the spectrum gets free_vibration_periods 0).
TEST(MotionSpec, OscillatorOnTheRecordsDisplacementHasItsSpectralPeak) {
  const double period = 0.5, zeta = 0.05;
  const std::string motion = std::string("{motion: {record: ") + kRecord + ", baseline: false}}";
  MotionSpec spec;
  spec.record = std::string(RAILQUAKE_SOURCE_DIR) + "/" + "models/" + kRecord;
  spec.baseline = false;
  const GroundMotion g = load_motion(spec);
  Model model = parse_model(oscillator_model(motion, period, zeta, g.duration()), model_path());
  Assembler assembler(model.system);
  testing::State s(assembler);
  testing::Recorder rec({assembler.q_index(0)});
  const RunSummary summary = IdaIntegrator(model.ida).run(assembler, s.y, s.yp, &rec);
  ASSERT_TRUE(summary.ok()) << summary.report();
  const auto ground = make_motion_function(g, MotionQuantity::displacement);
  double peak = 0.0;
  for (std::size_t i = 0; i < rec.times.size(); ++i)
    peak = std::max(peak, std::abs(rec.values[i][0] - ground->value(rec.times[i])));
  SpectrumOptions o;
  o.damping = zeta;
  o.free_vibration_periods = 0.0;
  const double sd = response_spectrum(g, {period}, o)[0].sd;
  EXPECT_NEAR(peak / sd, 1.0, 2e-4) << "peak " << peak << " SD " << sd;
  EXPECT_GT(sd, 0.01);  // El Centro at 0.5 s: several centimetres
  RecordProperty("sd_m", std::to_string(sd));
  RecordProperty("ida_peak_m", std::to_string(peak));
}

TEST(MotionSpec, DelayShiftsTheInputExactlyAndQuantitiesAreConsistent) {
  MotionSpec spec;
  spec.record = std::string(RAILQUAKE_SOURCE_DIR) + "/models/" + kRecord;
  const GroundMotion g = load_motion(spec);  // baseline-corrected by default
  ASSERT_EQ(g.processing.size(), 1u);
  spec.delay = 0.04;
  const auto delayed = motion_time_function(spec, g);
  spec.delay = 0.0;
  const auto plain = motion_time_function(spec, g);
  for (double t = 0.0; t < 30.0; t += 0.0137) {
    EXPECT_EQ(delayed->value(t), plain->value(t - 0.04)) << t;  // the same arithmetic
    EXPECT_EQ(delayed->rate(t), plain->rate(t - 0.04)) << t;
  }
  EXPECT_EQ(delayed->value(0.03), 0.0);  // not arrived yet
  spec.dominance_time = 7.5;
  EXPECT_EQ(dominance_time_of(spec, g), 7.5);  // the file's override wins
  spec.dominance_time.reset();
  const double computed = dominance_time_of(spec, g);
  EXPECT_GT(computed, 0.0);
  EXPECT_LT(computed, g.duration());
}

TEST(MotionSpec, ModelFileMotionSectionsAreCheckedWithTheirLocation) {
  struct Bad {
    std::string motion;
    const char* rule;
    int line;
  };
  const std::string rec = std::string("record: ") + kRecord;
  const Bad bad[] = {
      {"{motion: {" + rec + ", synthesis: motions/l2_spectrum_II_g2.yaml}}", "motion", 5},
      {"{motion: {record: none.AT2}}", "file-not-readable", 5},
      {"{motion: {" + rec + ", seed: 3}}", "motion", 5},
      {"{motion: {" + rec + ", quantity: jerk}}", "enum", 5},
      {"{motion: {" + rec + ", pga: 300}}", "unknown-key", 5},
      {"{motion: {" + rec + ", band_pass_hz: [5, 1]}}", "range", 5},
      {"{motion: {synthesis: motions/l2_spectrum_II_g2.yaml}}", "required", 5},
  };
  for (const Bad& b : bad) {
    SCOPED_TRACE(b.motion);
    try {
      parse_model(oscillator_model(b.motion, 0.5, 0.05, 1.0), model_path());
      ADD_FAILURE() << "no error";
    } catch (const ModelError& e) {
      EXPECT_EQ(e.rule, b.rule) << e.what();
      EXPECT_EQ(e.line, b.line) << e.what();
      EXPECT_EQ(e.file, model_path()) << e.what();
    }
  }
  // A bad record is reported in the record's own file.
  try {
    parse_model(oscillator_model("{motion: {record: motions/l2_spectrum_II_g2.yaml}}", 0.5, 0.05, 1.0), model_path());
    ADD_FAILURE() << "no error";
  } catch (const ModelError& e) {
    EXPECT_NE(e.file.find("l2_spectrum_II_g2.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace railquake
