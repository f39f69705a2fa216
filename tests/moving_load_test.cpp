// Moving constant force on a simply supported Euler-Bernoulli beam: midspan deflection vs
// Fryba's series solution (Fryba, Vibration of Solids and Structures under Moving Loads,
// 3rd ed. 1999, eq. 1.30, undamped), for speed parameters alpha = c / (2 f1 L) of 0.1,
// 0.25, 0.5 and 1.0, run by both integrators on 40 Hermite beam elements.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "railquake/integrators/ida.h"
#include "railquake/integrators/newmark.h"
#include "railquake/track/beam_line.h"
#include "railquake/track/moving_load.h"
#include "test_support.h"

namespace railquake {
namespace {

constexpr double kL = 10.0, kMu = 1000.0, kP = 1.0e5, kF1 = 4.0;
constexpr int kElements = 40;
const double kEI = kMu * std::pow(2.0 * kF1 * kL * kL / std::numbers::pi, 2);  // f1 = 4 Hz
const double kStatic = kP * kL * kL * kL / (48.0 * kEI);

// Fryba eq. 1.30 at x = L/2: v0 sum_j sin(j pi/2) [sin(j w t) - (a/j) sin(j^2 w1 t)] / (j^2 (j^2 - a^2)),
// v0 = 2 P L^3 / (pi^4 EI); at j = a the term takes its limit.
double fryba_midspan(double alpha, double t) {
  const double pi = std::numbers::pi;
  const double w1 = pi * pi / (kL * kL) * std::sqrt(kEI / kMu), w = alpha * w1;
  const double v0 = 2.0 * kP * kL * kL * kL / (std::pow(pi, 4) * kEI);
  double sum = 0.0;
  for (int j = 1; j <= 399; j += 2) {  // sin(j pi / 2) = 0 for even j
    const double s = (j % 4 == 1) ? 1.0 : -1.0, jj = j;
    const double wj = jj * jj * w1;
    double term;
    if (std::abs(jj - alpha) < 1e-12) {
      // lim (sin(j w t) - (a/j) sin(wj t)) / (j^2 - a^2) as a -> j
      term = (std::sin(wj * t) - wj * t * std::cos(wj * t)) / (2.0 * jj * jj * jj * jj);
    } else {
      term = (std::sin(jj * w * t) - alpha / jj * std::sin(wj * t)) / (jj * jj * (jj * jj - alpha * alpha));
    }
    sum += s * term;
  }
  return v0 * sum;
}

struct Result {
  double error = 0.0, daf_numeric = 0.0, daf_reference = 0.0;
  RunSummary summary;
};

template <class Integrator, class Options>
Result run(double alpha, Options o) {
  System s;
  BeamLine beam(s, "beam", 0.0, kL / kElements, kElements, BeamSection{kEI, kMu},
                {{0, kElements}, {}});
  const double speed = 2.0 * alpha * kF1 * kL;
  s.add<MovingForce>(beam, MovingLoadPath{0.0, speed, 4}, make_constant(kP));
  Assembler a(s);
  testing::State st(a);
  const double T = kL / speed;
  o.t_end = T;
  o.output_interval = T / 400.0;
  testing::Recorder rec({a.q_index(beam.deflection_dof(kElements / 2))});
  Result r;
  r.summary = Integrator(o).run(a, st.y, st.yp, &rec);
  double err = 0.0, ref_max = 0.0, num_max = 0.0;
  for (std::size_t i = 0; i < rec.times.size(); ++i) {
    const double ref = fryba_midspan(alpha, rec.times[i]);
    err = std::max(err, std::abs(rec.values[i][0] - ref));
    ref_max = std::max(ref_max, std::abs(ref));
    num_max = std::max(num_max, std::abs(rec.values[i][0]));
  }
  r.error = err / ref_max;
  r.daf_numeric = num_max / kStatic;
  r.daf_reference = ref_max / kStatic;
  return r;
}

class Fryba : public ::testing::TestWithParam<double> {};

TEST_P(Fryba, NewmarkMatchesSeries) {
  NewmarkOptions o;
  o.step = 2.5e-4;  // 1/1000 of the first period
  o.force_tolerance = 1e-4;  // N, on a 100 kN load
  const Result r = run<NewmarkIntegrator>(GetParam(), o);
  ASSERT_TRUE(r.summary.ok()) << r.summary.report();
  // Measured max error 7.1e-5 to 8.7e-5 of the peak over the four speeds (40 elements,
  // h = T1/1000: the period error (w h)^2/12 of the first modes dominates). Bound 3e-4;
  // the dynamic amplification factor to 1e-3 (measured: equal to 4 digits).
  EXPECT_LT(r.error, 3e-4) << "alpha " << GetParam();
  EXPECT_NEAR(r.daf_numeric, r.daf_reference, 1e-3 * r.daf_reference);
}

TEST_P(Fryba, IdaMatchesSeries) {
  IdaOptions o;
  o.rtol = 1e-6;
  o.atol = 1e-9;  // m, on deflections of 30 mm
  // defaults: max order 2, displacements-only error test (see IdaOptions)
  const Result r = run<IdaIntegrator>(GetParam(), o);
  ASSERT_TRUE(r.summary.ok()) << r.summary.report();
  // Measured 4.0e-5 at alpha 0.5 (rtol 1e-6); bound 3e-4 as for Newmark.
  EXPECT_LT(r.error, 3e-4) << "alpha " << GetParam();
  EXPECT_NEAR(r.daf_numeric, r.daf_reference, 1e-3 * r.daf_reference);
}

INSTANTIATE_TEST_SUITE_P(SpeedParameters, Fryba, ::testing::Values(0.1, 0.25, 0.5, 1.0));

TEST(FrybaReference, SeriesReducesToTheStaticDeflection) {
  // The reference itself: as alpha -> 0 the series is the static influence line, so with
  // the force at midspan w(L/2) = P L^3 / (48 EI) (the series converges as 1/j^4: 200
  // odd terms leave < 1e-7).
  const double alpha = 1e-9, speed = 2 * alpha * kF1 * kL;
  EXPECT_NEAR(fryba_midspan(alpha, kL / 2 / speed) / kStatic, 1.0, 1e-6);
}

}  // namespace
}  // namespace railquake
