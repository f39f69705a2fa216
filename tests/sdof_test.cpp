// Linear single-DOF oscillator m x'' + c x' + k x = F0 sin(w t) against its closed form
// (Chopra, Dynamics of Structures, sec. 3.2): both integrators, damped and undamped, free
// and forced; Newmark's observed order under step halving; IDA's error against rtol.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "railquake/elements/external_force.h"
#include "railquake/elements/point_mass.h"
#include "railquake/elements/spring_damper.h"
#include "railquake/integrators/ida.h"
#include "railquake/integrators/newmark.h"
#include "test_support.h"

namespace railquake {
namespace {

using railquake::testing::Recorder;
using railquake::testing::State;

struct Sdof {
  double m = 2.0, k = 2.0 * std::pow(2.0 * std::numbers::pi, 2);  // f_n = 1 Hz
  double zeta = 0.0, F0 = 0.0, w = 0.0, x0 = 0.05, v0 = 0.1;
  double c() const { return 2.0 * zeta * std::sqrt(k * m); }

  double exact(double t) const {
    const double wn = std::sqrt(k / m), wd = wn * std::sqrt(1.0 - zeta * zeta);
    double X = 0.0, phi = 0.0;
    if (F0 != 0.0) {
      X = F0 / std::hypot(k - m * w * w, c() * w);
      phi = std::atan2(c() * w, k - m * w * w);
    }
    const double xp0 = -X * std::sin(phi), vp0 = X * w * std::cos(phi);
    const double A = x0 - xp0, B = (v0 - vp0 + zeta * wn * A) / wd;
    return std::exp(-zeta * wn * t) * (A * std::cos(wd * t) + B * std::sin(wd * t)) +
           X * std::sin(w * t - phi);
  }

  System build() const {
    System s;
    const DofId x = s.add_dof("x", x0, v0);
    s.add<PointMass>(x, m);
    s.add<SpringDamper>(EndPoint::at(x), EndPoint::fixed(), k, c());
    if (F0 != 0.0) s.add<ExternalForce>(x, make_harmonic(F0, w / (2.0 * std::numbers::pi)));
    return s;
  }
};

// Max |x - exact| over the outputs, relative to max |exact|.
double max_error(const Sdof& p, const Recorder& r) {
  double e = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < r.times.size(); ++i) {
    const double ex = p.exact(r.times[i]);
    e = std::max(e, std::abs(r.values[i][0] - ex));
    scale = std::max(scale, std::abs(ex));
  }
  return e / scale;
}

double run_newmark(const Sdof& p, double h, double t_end = 3.0) {
  System s = p.build();
  Assembler a(s);
  State st(a);
  NewmarkOptions o;
  o.t_end = t_end;
  o.step = h;
  o.output_interval = 0.04;  // a multiple of every step used: outputs fall on steps
  // Round-off of the inertia term is about eps m |q| / (beta h^2) = 1.4e-11 N at h = 2.5 ms;
  // 1e-9 N stays 100x above it and moves x by < 1e-10 m, far below the errors measured.
  o.force_tolerance = 1e-9;
  o.displacement_tolerance = 0.0;
  Recorder rec({a.q_index(0)});
  const RunSummary sum = NewmarkIntegrator(o).run(a, st.y, st.yp, &rec);
  EXPECT_EQ(sum.reason, TerminationReason::completed) << sum.report();
  return max_error(p, rec);
}

double run_ida(const Sdof& p, double rtol, double t_end = 3.0) {
  System s = p.build();
  Assembler a(s);
  State st(a);
  IdaOptions o;
  o.t_end = t_end;
  o.output_interval = 0.01;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;  // displacements ~0.05 m, velocities ~0.3 m/s
  // One smooth mode, no stiff high modes: the full-order, full-error-test setting is the
  // meaningful one for "error falls with rtol" (the defaults are tuned for rail models).
  o.max_order = 5;
  o.error_test = ErrorTestScope::all;
  Recorder rec({a.q_index(0)});
  const RunSummary sum = IdaIntegrator(o).run(a, st.y, st.yp, &rec);
  EXPECT_EQ(sum.reason, TerminationReason::completed) << sum.report();
  EXPECT_GT(sum.steps, 0);
  EXPECT_GT(sum.jacobian_evaluations, 0);
  return max_error(p, rec);
}

TEST(Sdof, NewmarkFreeUndampedIsSecondOrder) {
  Sdof p;
  const double e1 = run_newmark(p, 0.01), e2 = run_newmark(p, 0.005), e3 = run_newmark(p, 0.0025);
  // Average acceleration has a period error of (w h)^2 / 12 (Hughes 9.3): second order.
  // Observed orders log2(e1/e2) within 0.1 of 2 (the asymptotic regime at w h <= 0.06).
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.1);
  EXPECT_NEAR(std::log2(e2 / e3), 2.0, 0.1);
  EXPECT_LT(e3, 2e-3);
}

TEST(Sdof, NewmarkForcedDampedIsSecondOrder) {
  Sdof p;
  p.zeta = 0.05;
  p.F0 = 10.0;
  p.w = 2.0 * std::numbers::pi * 1.7;
  const double e1 = run_newmark(p, 0.01), e2 = run_newmark(p, 0.005), e3 = run_newmark(p, 0.0025);
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.15);
  EXPECT_NEAR(std::log2(e2 / e3), 2.0, 0.15);
}

TEST(Sdof, IdaErrorShrinksWithTolerance) {
  for (double zeta : {0.0, 0.05}) {
    Sdof p;
    p.zeta = zeta;
    p.F0 = zeta > 0.0 ? 10.0 : 0.0;
    p.w = 2.0 * std::numbers::pi * 1.7;
    const double e4 = run_ida(p, 1e-4), e6 = run_ida(p, 1e-6), e8 = run_ida(p, 1e-8);
    // BDF global error is not exactly proportional to rtol; two decades of rtol must buy
    // at least one decade of error, and the tightest run must be accurate.
    EXPECT_LT(e6, e4 / 10.0) << "zeta " << zeta;
    EXPECT_LT(e8, e6 / 10.0) << "zeta " << zeta;
    EXPECT_LT(e8, 1e-5) << "zeta " << zeta;
  }
}

TEST(Sdof, HhtAlphaDampsButStaysSecondOrder) {
  Sdof p;
  auto run = [&](double h) {
    System s = p.build();
    Assembler a(s);
    State st(a);
    NewmarkOptions o;
    o.t_end = 3.0;
    o.step = h;
    o.output_interval = 0.04;
    o.hht_alpha = -0.1;
    o.force_tolerance = 1e-9;  // as in run_newmark
    o.displacement_tolerance = 0.0;
    Recorder rec({a.q_index(0)});
    EXPECT_TRUE(NewmarkIntegrator(o).run(a, st.y, st.yp, &rec).ok());
    return max_error(p, rec);
  };
  const double e1 = run(0.01), e2 = run(0.005);
  // HHT with alpha = -0.1 is second order (Hilber-Hughes-Taylor 1977).
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.2);
}

}  // namespace
}  // namespace railquake
