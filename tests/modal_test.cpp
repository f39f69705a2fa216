// Linearised modal analysis (analysis/modal.h) against closed forms: a 2-DOF chain (the
// quadratic in w^2), a damped SDOF (wn, zeta), a simply supported Euler-Bernoulli beam of
// Hermite elements (n pi / L)^2 sqrt(EI / mu), Rayleigh damping ratios, M- and
// K-orthogonality, a circulatory (follower-force-like) coupling that flutters, a Maxwell
// damper's internal variable vs the cubic characteristic polynomial and vs the same model
// with a massless node, an algebraic internal variable, linearisation about a Hertz static
// equilibrium, and the refusals.
//
// Tolerances. Eigenvalues come from a backward-stable QR iteration on the balanced state
// matrix A: each simple eigenvalue moves by about eps ||A|| times a modest condition number,
// so the relative error is about eps ||A|| / |lambda|: 1e-15 on the chain and the SDOF, up
// to 1.5e-12 on the beam's lowest mode (||A|| ~ 3e4 against |lambda_1| ~ 22 rad/s), measured.
// kEig = 1e-10 leaves room over that and still fails on any modelling error (a wrong sign,
// a lost term, a dropped variable is >= 1e-3); without balancing the beam is off by 5e-9
// and fails, as it should.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include <Eigen/Dense>

#include "railquake/analysis/modal.h"
#include "railquake/contact/hertz_spring.h"
#include "railquake/elements/point_mass.h"
#include "railquake/elements/spring_damper.h"
#include "railquake/integrators/static_equilibrium.h"
#include "railquake/system/jacobian_check.h"
#include "railquake/track/beam_line.h"
#include "test_support.h"

namespace railquake {
namespace {

using cd = std::complex<double>;
using railquake::testing::State;

constexpr double kPi = std::numbers::pi;
constexpr double kEig = 1e-10;  // relative, on eigenvalues and frequencies (see above)

// --- test components ---------------------------------------------------------------------

// A circulatory coupling F_v1 += p q2, F_v2 += -p q1: a non-symmetric stiffness, the shape
// of creep's lateral/yaw coupling on a wheelset (and of a follower force, Ziegler 1952).
class CirculatoryCoupling final : public Component {
 public:
  CirculatoryCoupling(DofId a, DofId b, double p) : Component({a, b}, 0), p_(p) {}
  std::string_view type_name() const override { return "circulatory_coupling"; }

 protected:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override {
    r[0] = p_ * s.q[1];
    r[1] = -p_ * s.q[0];
    return EvalStatus::ok;
  }
  EvalStatus DoJacobian(const LocalState&, double, LocalMatrix J) const override {
    J(0, 1) = p_;
    J(1, 0) = -p_;
    return EvalStatus::ok;
  }

 private:
  double p_;
};

// Maxwell element from a DOF to the ground: spring k_s in series with a damper c; the
// internal variable z is the damper's stroke (a rate law):
//   F_v += k_s (x - z),   F_z = c z' - k_s (x - z).
class MaxwellToGround final : public Component {
 public:
  MaxwellToGround(DofId x, double k_s, double c) : Component({x}, 1), k_(k_s), c_(c) {}
  std::string_view type_name() const override { return "maxwell_to_ground"; }

 protected:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override {
    const double f = k_ * (s.q[0] - s.z[0]);
    r[0] = f;
    r[1] = c_ * s.zp[0] - f;
    return EvalStatus::ok;
  }
  EvalStatus DoJacobian(const LocalState&, double cj, LocalMatrix J) const override {
    // columns [q, v, z]
    J(0, 0) = k_;
    J(0, 2) = -k_;
    J(1, 0) = -k_;
    J(1, 2) = k_ + cj * c_;
    return EvalStatus::ok;
  }

 private:
  double k_, c_;
};

// A spring whose force is an algebraic internal variable: F_v += z, F_z = z - k x = 0.
class AlgebraicSpring final : public Component {
 public:
  AlgebraicSpring(DofId x, double k) : Component({x}, 1), k_(k) {}
  std::string_view type_name() const override { return "algebraic_spring"; }
  bool internal_is_differential(int) const override { return false; }

 protected:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override {
    r[0] = s.z[0];
    r[1] = s.z[0] - k_ * s.q[0];
    return EvalStatus::ok;
  }
  EvalStatus DoJacobian(const LocalState&, double, LocalMatrix J) const override {
    J(0, 2) = 1.0;
    J(1, 0) = -k_;
    J(1, 2) = 1.0;
    return EvalStatus::ok;
  }

 private:
  double k_;
};

// Its Jacobian always fails (recoverable): modal analysis must say so, not go on.
class FailingJacobian final : public Component {
 public:
  explicit FailingJacobian(DofId x) : Component({x}, 0) {}
  std::string_view type_name() const override { return "failing_jacobian"; }

 protected:
  EvalStatus DoResidual(const LocalState&, LocalVector) const override { return EvalStatus::ok; }
  EvalStatus DoJacobian(const LocalState&, double, LocalMatrix) const override {
    return EvalStatus::recoverable;
  }
};

ModalResult analyse(System& s, const ModalOptions& o = {}) {
  Assembler a(s);
  State st(a);
  return modal_analysis(a, 0.0, st.y, st.yp, o);
}

std::vector<const Mode*> of_kind(const ModalResult& r, ModeKind k) {
  std::vector<const Mode*> out;
  for (const Mode& m : r.modes)
    if (m.kind == k) out.push_back(&m);
  return out;
}

// --- the test components' own Jacobians (style: every Jacobian is checked) -----------------

TEST(ModalTestComponents, JacobiansMatchFiniteDifferences) {
  Eigen::VectorXd y2(4), yp2(4), y1(3), yp1(3);
  y2 << 0.01, -0.02, 0.3, 0.1;
  yp2 << 0.3, 0.1, -2.0, 1.0;
  y1 << 0.01, 0.3, -0.004;
  yp1 << 0.3, -2.0, 0.7;
  const CirculatoryCoupling cc(0, 1, 3.5e3);
  const MaxwellToGround mx(0, 2e4, 150.0);
  const AlgebraicSpring as(0, 8e3);
  for (const Component* c : std::initializer_list<const Component*>{&mx, &as}) {
    const auto r = check_component_jacobian(*c, 0.0, y1, yp1, 40.0);
    EXPECT_TRUE(r.ok) << c->type_name() << ": " << r.report();
  }
  const auto r = check_component_jacobian(cc, 0.0, y2, yp2, 40.0);
  EXPECT_TRUE(r.ok) << r.report();
}

// --- closed forms --------------------------------------------------------------------------

// ground -k1- m1 -k2- m2:  m1 m2 w^4 - (m1 k2 + m2 (k1 + k2)) w^2 + k1 k2 = 0.
struct Chain {
  double m1 = 10.0, m2 = 5.0, k1 = 4.0e4, k2 = 2.0e4, c1 = 0.0;
  System build() const {
    System s;
    const DofId a = s.add_dof("m1"), b = s.add_dof("m2");
    s.add<PointMass>(a, m1);
    s.add<PointMass>(b, m2);
    s.add<SpringDamper>(EndPoint::at(a), EndPoint::fixed(), k1, c1);
    s.add<SpringDamper>(EndPoint::at(b), EndPoint::at(a), k2, 0.0);
    return s;
  }
  std::array<double, 2> omega() const {
    const double A = m1 * m2, B = -(m1 * k2 + m2 * (k1 + k2)), C = k1 * k2;
    const double disc = std::sqrt(B * B - 4.0 * A * C);
    return {std::sqrt((-B - disc) / (2.0 * A)), std::sqrt((-B + disc) / (2.0 * A))};
  }
};

TEST(ModalChain, TwoDofFrequenciesAndShapesMatchTheQuadraticFormula) {
  const Chain ch;
  System s = ch.build();
  const ModalResult r = analyse(s);
  ASSERT_TRUE(r.ok()) << r.report();
  const auto w = ch.omega();
  const auto osc = of_kind(r, ModeKind::oscillatory);
  ASSERT_EQ(osc.size(), 2u) << r.report();
  ASSERT_EQ(r.undamped_modes.size(), 2u) << r.undamped_note;
  EXPECT_TRUE(r.undamped_computed);
  for (int k = 0; k < 2; ++k) {
    const double f = w[k] / (2.0 * kPi);
    EXPECT_NEAR(osc[k]->frequency_hz, f, kEig * f);
    EXPECT_NEAR(osc[k]->damped_frequency_hz, f, kEig * f);  // undamped: f_d = f
    EXPECT_NEAR(osc[k]->damping_ratio, 0.0, kEig);
    EXPECT_NEAR(r.undamped_modes[k].frequency_hz, f, kEig * f);
    // Shape: from the first row of (K - w^2 M) phi = 0, phi2 / phi1 = (k1 + k2 - w^2 m1) / k2.
    const double ratio = (ch.k1 + ch.k2 - w[k] * w[k] * ch.m1) / ch.k2;
    const Eigen::VectorXcd& phi = osc[k]->shape;
    const double big = std::max(1.0, std::abs(ratio));
    EXPECT_NEAR(std::abs(phi[0]), 1.0 / big, kEig);
    EXPECT_NEAR(std::abs(phi[1]), std::abs(ratio) / big, kEig);
    // Normalisation: the largest component is exactly 1 (real, positive), and an undamped
    // mode is real (a standing wave) up to round-off.
    Eigen::Index imax = 0;
    phi.cwiseAbs().maxCoeff(&imax);
    EXPECT_EQ(phi[imax], cd(1.0, 0.0));
    EXPECT_LT(phi.imag().cwiseAbs().maxCoeff(), kEig);
    EXPECT_NEAR(r.undamped_modes[k].shape[1] / r.undamped_modes[k].shape[0], ratio, kEig * big);
  }
  EXPECT_EQ(r.num_zero_eigenvalues, 0);
  EXPECT_EQ(r.eigenvalues.size(), 4u);
  // Mode 1 is in phase (m2 moves more), mode 2 out of phase (m1 moves more).
  EXPECT_EQ(dominant_dofs(*osc[0], 1).at(0).name, "m2");
  EXPECT_EQ(dominant_dofs(*osc[1], 1).at(0).name, "m1");
  const std::string rep = r.report();
  EXPECT_NE(rep.find("oscillatory"), std::string::npos) << rep;
  EXPECT_NE(rep.find("m2"), std::string::npos) << rep;
  EXPECT_NE(rep.find("stable"), std::string::npos) << rep;
}

TEST(ModalChain, HeldDofsAreClamped) {
  const Chain ch;
  System s = ch.build();
  ModalOptions o;
  o.dofs = {"m1"};  // m2 held: m1 sits on k1 + k2
  const ModalResult r = analyse(s, o);
  ASSERT_TRUE(r.ok()) << r.report();
  ASSERT_EQ(r.modes.size(), 1u);
  const double f = std::sqrt((ch.k1 + ch.k2) / ch.m1) / (2.0 * kPi);
  EXPECT_NEAR(r.modes[0].frequency_hz, f, kEig * f);
  ASSERT_EQ(r.dofs->names.size(), 1u);
  EXPECT_EQ(r.dofs->names[0], "m1");
  EXPECT_EQ(r.linearised.K.rows(), 1);
  EXPECT_DOUBLE_EQ(r.linearised.K(0, 0), ch.k1 + ch.k2);
}

TEST(ModalChain, FrequencyCutoffDropsHighModesButNotTheirStability) {
  const Chain ch;
  System s = ch.build();
  ModalOptions o;
  const auto w = ch.omega();
  o.max_frequency_hz = 0.5 * (w[0] + w[1]) / (2.0 * kPi);
  const ModalResult r = analyse(s, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.modes.size(), 1u);
  EXPECT_EQ(r.undamped_modes.size(), 1u);
  EXPECT_EQ(r.eigenvalues.size(), 4u);
}

// m x'' + c x' + k x = 0: lambda = -zeta wn +- i wn sqrt(1 - zeta^2) (Chopra sec. 2.2).
TEST(ModalSdof, DampedFrequencyAndRatioMatchClosedForm) {
  const double m = 2.0, k = 2.0 * std::pow(2.0 * kPi * 1.3, 2);  // f_n = 1.3 Hz
  const double wn = std::sqrt(k / m);
  for (double zeta : {0.02, 0.3, 0.9}) {
    System s;
    const DofId x = s.add_dof("x");
    s.add<PointMass>(x, m);
    s.add<SpringDamper>(EndPoint::at(x), EndPoint::fixed(), k, 2.0 * zeta * std::sqrt(k * m));
    const ModalResult r = analyse(s);
    ASSERT_TRUE(r.ok()) << r.report();
    ASSERT_EQ(r.modes.size(), 1u) << r.report();
    const Mode& md = r.modes[0];
    EXPECT_EQ(md.kind, ModeKind::oscillatory);
    EXPECT_NEAR(md.frequency_hz, wn / (2.0 * kPi), kEig * wn);
    EXPECT_NEAR(md.damping_ratio, zeta, kEig);
    EXPECT_NEAR(md.damped_frequency_hz, wn * std::sqrt(1.0 - zeta * zeta) / (2.0 * kPi), kEig * wn);
    EXPECT_NEAR(r.max_real_part, -zeta * wn, kEig * wn);
    EXPECT_TRUE(r.stable());
    // Undamped modes ignore C: wn.
    ASSERT_EQ(r.undamped_modes.size(), 1u);
    EXPECT_NEAR(r.undamped_modes[0].omega_squared, wn * wn, kEig * wn * wn);
  }
  // Overdamped, zeta = 2: two real roots -wn (zeta -+ sqrt(zeta^2 - 1)).
  System s;
  const DofId x = s.add_dof("x");
  s.add<PointMass>(x, m);
  s.add<SpringDamper>(EndPoint::at(x), EndPoint::fixed(), k, 2.0 * 2.0 * std::sqrt(k * m));
  const ModalResult r = analyse(s);
  ASSERT_TRUE(r.ok());
  const auto real = of_kind(r, ModeKind::non_oscillatory);
  ASSERT_EQ(real.size(), 2u) << r.report();
  EXPECT_NEAR(real[0]->eigenvalue.real(), -wn * (2.0 - std::sqrt(3.0)), kEig * wn);
  EXPECT_NEAR(real[1]->eigenvalue.real(), -wn * (2.0 + std::sqrt(3.0)), kEig * wn);
  EXPECT_EQ(real[0]->damping_ratio, 1.0);
  EXPECT_EQ(real[0]->shape[0], cd(1.0, 0.0));
}

// A free mass: the double root at 0 is reported as zero and kept out of the stability
// margin (round-off may split it into +-1e-9, which must not read as "unstable").
TEST(ModalSdof, FreeRigidBodyIsAZeroEigenvalueNotAnInstability) {
  System s;
  const DofId x = s.add_dof("x"), y = s.add_dof("y");
  s.add<PointMass>(x, 3.0);
  s.add<PointMass>(y, 1.0);
  s.add<SpringDamper>(EndPoint::at(x), EndPoint::at(y), 300.0, 0.0);  // nothing to ground
  const ModalResult r = analyse(s);
  ASSERT_TRUE(r.ok()) << r.report();
  EXPECT_EQ(r.num_zero_eigenvalues, 2);
  const auto osc = of_kind(r, ModeKind::oscillatory);
  ASSERT_EQ(osc.size(), 1u) << r.report();
  const double w = std::sqrt(300.0 * (1.0 / 3.0 + 1.0));  // k / reduced mass
  EXPECT_NEAR(osc[0]->frequency_hz, w / (2.0 * kPi), kEig * w);
  EXPECT_LE(r.max_real_part, kEig * w);
  EXPECT_TRUE(r.stable());
  ASSERT_FALSE(r.modes.empty());
  EXPECT_EQ(r.modes[0].kind, ModeKind::zero);
  EXPECT_TRUE(std::isnan(r.modes[0].damping_ratio));
  // The undamped problem sees w^2 = 0 for the rigid-body mode, with equal displacements.
  ASSERT_EQ(r.undamped_modes.size(), 2u);
  EXPECT_NEAR(r.undamped_modes[0].omega_squared, 0.0, kEig * w * w);
  EXPECT_NEAR(r.undamped_modes[0].shape[0], r.undamped_modes[0].shape[1], kEig);
}

// --- simply supported beam -------------------------------------------------------------

struct SsBeam {
  double L = 12.0, EI = 6.4e6, mu = 60.0;  // about a UIC60 rail's EI [N m^2] and mass [kg/m]
  double alpha_m = 0.0, beta_k = 0.0;
  double exact_hz(int n) const {
    return std::pow(n * kPi / L, 2) * std::sqrt(EI / mu) / (2.0 * kPi);
  }
  ModalResult run(int elements, const ModalOptions& o = {}) const {
    System s;
    BeamLine beam(s, "b", 0.0, L / elements, elements, BeamSection{EI, mu, alpha_m, beta_k},
                  BeamSupports{{0, elements}, {}});
    return analyse(s, o);
  }
};

TEST(ModalBeam, SimplySupportedMatchesEulerBernoulliFrequencies) {
  const SsBeam b;
  constexpr int kElements = 10;
  const ModalResult r = b.run(kElements);
  ASSERT_TRUE(r.ok()) << r.report();
  const auto osc = of_kind(r, ModeKind::oscillatory);
  ASSERT_GE(osc.size(), 3u);
  ASSERT_GE(r.undamped_modes.size(), 3u);
  std::array<double, 3> err{};
  for (int n = 1; n <= 3; ++n) {
    const double f = b.exact_hz(n);
    err[n - 1] = (osc[n - 1]->frequency_hz - f) / f;
    // FE convergence tolerance. Hermite cubics with consistent mass are a Rayleigh-Ritz
    // method: frequencies converge from above, as O(h^4) (Strang & Fix 1973, sec. 6.3:
    // eigenvalue error h^(2(k+1-m)), k = 3, m = 2). The measured error is 6.7e-6, 1.07e-4,
    // 5.3e-4 for n = 1..3 at 10 elements, i.e. (k_n h)^4 / 1440 (k_n = n pi / L) to within
    // 3 %: bounded by 1.1x that, so that any change to the element matrices shows (lumped
    // mass would fall below the exact value and fail the first check).
    const double kh = n * kPi / b.L * (b.L / kElements);
    EXPECT_GT(err[n - 1], 0.0) << "mode " << n << " below the exact value";
    EXPECT_LT(err[n - 1], 1.1 * std::pow(kh, 4) / 1440.0) << "mode " << n;
    EXPECT_NEAR(r.undamped_modes[n - 1].frequency_hz, osc[n - 1]->frequency_hz,
                kEig * osc[n - 1]->frequency_hz);
    // A bending mode is carried by the deflections (their kinetic share dominates).
    const auto top = dominant_dofs(*osc[n - 1], 1);
    ASSERT_EQ(top.size(), 1u);
    EXPECT_EQ(top[0].name.substr(0, 3), "b.w");
  }
  // Order check: halving h divides the error by 2^4 (observed order within 0.2 of 4).
  const ModalResult r2 = b.run(2 * kElements);
  ASSERT_TRUE(r2.ok());
  const auto osc2 = of_kind(r2, ModeKind::oscillatory);
  for (int n = 1; n <= 3; ++n) {
    const double e2 = (osc2[n - 1]->frequency_hz - b.exact_hz(n)) / b.exact_hz(n);
    EXPECT_NEAR(std::log2(err[n - 1] / e2), 4.0, 0.2) << "mode " << n;
  }
}

TEST(ModalBeam, RayleighDampingRatiosMatchAlphaOver2wPlusBetaWOver2) {
  SsBeam b;
  b.alpha_m = 0.8;     // 1/s
  b.beta_k = 2.0e-4;   // s
  const ModalResult r = b.run(12);
  ASSERT_TRUE(r.ok()) << r.report();
  ASSERT_TRUE(r.undamped_computed) << r.undamped_note;
  const auto osc = of_kind(r, ModeKind::oscillatory);
  ASSERT_GE(osc.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    // C = alpha M + beta K is diagonal on the discrete undamped modes, so each decouples:
    // zeta = alpha / (2 w) + beta w / 2 exactly, with w the discrete frequency (Chopra 11.4).
    const double w = std::sqrt(r.undamped_modes[k].omega_squared);
    EXPECT_NEAR(osc[k]->damping_ratio, b.alpha_m / (2.0 * w) + b.beta_k * w / 2.0, kEig)
        << "mode " << k + 1;
    EXPECT_NEAR(osc[k]->frequency_hz, w / (2.0 * kPi), kEig * w);
  }
}

TEST(ModalOrthogonality, UndampedShapesAreMAndKOrthogonal) {
  const SsBeam b;
  const ModalResult r = b.run(10);
  ASSERT_TRUE(r.undamped_computed) << r.undamped_note;
  const Eigen::MatrixXd& M = r.linearised.M;
  const Eigen::MatrixXd& K = r.linearised.K;
  const auto& u = r.undamped_modes;
  ASSERT_GE(u.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(u[i].shape.dot(M * u[i].shape), u[i].modal_mass, kEig * u[i].modal_mass);
    EXPECT_NEAR(u[i].modal_stiffness / u[i].modal_mass, u[i].omega_squared,
                kEig * u[i].omega_squared);
    for (std::size_t j = 0; j < i; ++j) {
      // Relative to sqrt(m_i m_j): the eigensolver's vectors are M-orthogonal to a few eps
      // times cond(M) (~1e2 here); 1e-10 is far above that and far below a real coupling.
      const double mij = u[i].shape.dot(M * u[j].shape);
      const double kij = u[i].shape.dot(K * u[j].shape);
      EXPECT_LT(std::abs(mij), kEig * std::sqrt(u[i].modal_mass * u[j].modal_mass)) << i << "," << j;
      EXPECT_LT(std::abs(kij), kEig * std::sqrt(u[i].modal_stiffness * u[j].modal_stiffness))
          << i << "," << j;
    }
  }
  // Normalisation: largest |component| 1, positive.
  for (const auto& m : u) EXPECT_DOUBLE_EQ(m.shape.maxCoeff(), 1.0);
}

// --- non-symmetric stiffness: flutter ---------------------------------------------------

// M = m I, C = c I, K = [[k1, p], [-p, k2]]. K's eigenvalues kappa = a +- i b with
// a = (k1 + k2) / 2, b = sqrt(p^2 - ((k1 - k2) / 2)^2) once |p| > |k1 - k2| / 2; each gives
// m lambda^2 + c lambda + kappa = 0 (M and C are multiples of I, so K's eigenvectors
// decouple). At the boundary lambda = i w: a = m w^2 and c w = b, so
//   p_crit^2 = ((k1 - k2) / 2)^2 + c^2 a / m.
struct Flutter {
  double m = 1.0, k1 = 100.0, k2 = 64.0, c = 0.5;
  System build(double p) const {
    System s;
    const DofId a = s.add_dof("u"), b = s.add_dof("w");
    s.add<PointMass>(a, m);
    s.add<PointMass>(b, m);
    s.add<SpringDamper>(EndPoint::at(a), EndPoint::fixed(), k1, c);
    s.add<SpringDamper>(EndPoint::at(b), EndPoint::fixed(), k2, c);
    s.add<CirculatoryCoupling>(a, b, p);
    return s;
  }
  std::vector<cd> lambdas(double p) const {
    const double a = 0.5 * (k1 + k2), h = 0.5 * (k1 - k2);
    const cd b = std::sqrt(cd(p * p - h * h, 0.0));
    std::vector<cd> out;
    for (cd kappa : {a + cd(0, 1) * b, a - cd(0, 1) * b})
      for (double sign : {1.0, -1.0})
        out.push_back((-c + sign * std::sqrt(c * c - 4.0 * m * kappa)) / (2.0 * m));
    return out;
  }
  double p_crit() const {
    const double a = 0.5 * (k1 + k2), h = 0.5 * (k1 - k2);
    return std::sqrt(h * h + c * c * a / m);
  }
};

TEST(ModalFlutter, CirculatoryCouplingMatchesTheHandComputed2x2) {
  const Flutter fl;
  for (double p : {10.0, 25.0}) {  // below and above p_crit = 18.56
    System s = fl.build(p);
    const ModalResult r = analyse(s);
    ASSERT_TRUE(r.ok()) << r.report();
    EXPECT_FALSE(r.linearised.K_symmetric);
    EXPECT_TRUE(r.linearised.M_symmetric);
    EXPECT_FALSE(r.undamped_computed);
    EXPECT_NE(r.undamped_note.find("K is not symmetric"), std::string::npos) << r.undamped_note;
    ASSERT_EQ(r.eigenvalues.size(), 4u);
    double expected_max = -1e300;
    for (const cd& lam : fl.lambdas(p)) {
      expected_max = std::max(expected_max, lam.real());
      double nearest = 1e300;
      for (const cd& got : r.eigenvalues) nearest = std::min(nearest, std::abs(got - lam));
      EXPECT_LT(nearest, kEig * std::abs(lam)) << "p " << p << ": " << lam;
    }
    EXPECT_NEAR(r.max_real_part, expected_max, kEig * std::sqrt(fl.k1 / fl.m));  // |lambda| ~ 10
    EXPECT_EQ(r.stable(), p < fl.p_crit()) << r.report();
  }
  // Undamped above the divergence-free threshold |k1 - k2| / 2 = 18: a growing pair.
  Flutter undamped = fl;
  undamped.c = 0.0;
  System s = undamped.build(30.0);
  const ModalResult r = analyse(s);
  ASSERT_TRUE(r.ok());
  // kappa = 82 +- 24 i, lambda = sqrt(-kappa): Re = sqrt((|kappa| - 82) / 2).
  const double re = std::sqrt((std::hypot(82.0, 24.0) - 82.0) / 2.0);
  EXPECT_NEAR(r.max_real_part, re, kEig * std::sqrt(undamped.k1 / undamped.m));
  EXPECT_FALSE(r.stable());
  EXPECT_NE(r.report().find("UNSTABLE"), std::string::npos);
}

TEST(ModalFlutter, BisectionFindsTheCriticalCoupling) {
  const Flutter fl;
  const auto margin = [&](double p) {
    System s = fl.build(p);
    Assembler a(s);
    State st(a);
    return max_real_part(a, 0.0, st.y, st.yp);
  };
  // Near p_crit, Re(lambda) ~ slope (p - p_crit) with slope ~ 0.1 and eigenvalue error
  // ~1e-14: a 1e-9 bracket is resolvable, and 1e-8 absolute on p ~ 18.6 is a clear test.
  const StabilityBoundary b = find_stability_boundary(margin, 5.0, 40.0, 1e-9);
  ASSERT_TRUE(b.found) << b.message;
  EXPECT_NEAR(b.parameter, fl.p_crit(), 1e-8);
  EXPECT_LE(b.margin_lo, 0.0);
  EXPECT_GT(b.margin_hi, 0.0);
  // No crossing in a stable bracket: said so.
  const StabilityBoundary none = find_stability_boundary(margin, 1.0, 10.0, 1e-6);
  EXPECT_FALSE(none.found);
  EXPECT_NE(none.message.find("both ends stable"), std::string::npos) << none.message;
  EXPECT_FALSE(find_stability_boundary(margin, 10.0, 1.0, 1e-6).found);
}

// --- internal variables and massless DOFs ----------------------------------------------

// Mass m on k0 and a Maxwell element (k_s in series with c): with Z(s) = k_s x / (c s + k_s),
// (m s^2 + k0 + k_s)(c s + k_s) - k_s^2 = 0, i.e.
//   m c s^3 + m k_s s^2 + (k0 + k_s) c s + k0 k_s = 0   (three roots: z is not dropped).
struct MaxwellModel {
  double m = 4.0, k0 = 1.0e3, k_s = 3.0e3, c = 60.0;
  cd characteristic(cd s) const {
    return m * c * s * s * s + m * k_s * s * s + (k0 + k_s) * c * s + k0 * k_s;
  }
  double characteristic_scale(cd s) const {
    const double a = std::abs(s);
    return m * c * a * a * a + m * k_s * a * a + (k0 + k_s) * c * a + k0 * k_s;
  }
};

TEST(ModalInternal, MaxwellDamperStrokeIsKeptInTheStateSpace) {
  const MaxwellModel mm;
  System s;
  const DofId x = s.add_dof("x");
  s.add<PointMass>(x, mm.m);
  s.add<SpringDamper>(EndPoint::at(x), EndPoint::fixed(), mm.k0, 0.0);
  s.add<MaxwellToGround>(x, mm.k_s, mm.c).set_name("maxwell");
  const ModalResult r = analyse(s);
  ASSERT_TRUE(r.ok()) << r.report();
  ASSERT_EQ(r.eigenvalues.size(), 3u) << r.report();
  ASSERT_EQ(r.linearised.internal_names.size(), 1u);
  EXPECT_EQ(r.linearised.internal_names[0], "maxwell.z0");
  for (const cd& lam : r.eigenvalues)
    EXPECT_LT(std::abs(mm.characteristic(lam)), kEig * mm.characteristic_scale(lam)) << lam;
  const auto osc = of_kind(r, ModeKind::oscillatory);
  const auto real = of_kind(r, ModeKind::non_oscillatory);
  ASSERT_EQ(osc.size(), 1u);
  ASSERT_EQ(real.size(), 1u);  // the relaxation root
  EXPECT_GT(osc[0]->damping_ratio, 0.0);
  EXPECT_LT(real[0]->eigenvalue.real(), 0.0);
  ASSERT_EQ(osc[0]->internal_shape.size(), 1u);
  // The stroke follows x by Z/X = k_s / (c lambda + k_s).
  const cd lam = osc[0]->eigenvalue;
  const cd ratio = osc[0]->internal_shape[0] / osc[0]->shape[0];
  EXPECT_LT(std::abs(ratio - mm.k_s / (mm.c * lam + mm.k_s)), kEig);
  EXPECT_NE(r.undamped_note.find("instantaneous"), std::string::npos) << r.undamped_note;
  EXPECT_TRUE(r.stable());
}

TEST(ModalInternal, MasslessNodeWithADamperGivesTheSameRootsAsTheMaxwellVariable) {
  // The same Maxwell element built from a massless DOF y: x -k_s- y -c- ground.
  const MaxwellModel mm;
  System s;
  const DofId x = s.add_dof("x"), y = s.add_dof("y");
  s.add<PointMass>(x, mm.m);
  s.add<SpringDamper>(EndPoint::at(x), EndPoint::fixed(), mm.k0, 0.0);
  s.add<SpringDamper>(EndPoint::at(x), EndPoint::at(y), mm.k_s, 0.0);
  s.add<SpringDamper>(EndPoint::at(y), EndPoint::fixed(), 0.0, mm.c);
  const ModalResult r = analyse(s);
  ASSERT_TRUE(r.ok()) << r.report();
  ASSERT_EQ(r.eigenvalues.size(), 3u) << r.report();  // v_y eliminated, q_y kept
  for (const cd& lam : r.eigenvalues)
    EXPECT_LT(std::abs(mm.characteristic(lam)), kEig * mm.characteristic_scale(lam)) << lam;
  EXPECT_FALSE(r.linearised.M_positive_definite);
  EXPECT_FALSE(r.undamped_computed);
  EXPECT_NE(r.undamped_note.find("positive definite"), std::string::npos) << r.undamped_note;
  // The massless node moves: y / x = k_s / (c lambda + k_s), as the stroke above.
  const auto osc = of_kind(r, ModeKind::oscillatory);
  ASSERT_EQ(osc.size(), 1u);
  const cd lam = osc[0]->eigenvalue;
  EXPECT_LT(std::abs(osc[0]->shape[1] / osc[0]->shape[0] - mm.k_s / (mm.c * lam + mm.k_s)), kEig);
}

TEST(ModalInternal, HeldDofLeavesAPureInternalRelaxationMode) {
  // x (with the Maxwell element) held; the stroke relaxes alone: c z' + k_s z = 0,
  // lambda = -k_s / c, and its mode has no displacement part.
  const MaxwellModel mm;
  System s;
  const DofId x = s.add_dof("x"), y = s.add_dof("y");
  s.add<PointMass>(x, mm.m);
  s.add<MaxwellToGround>(x, mm.k_s, mm.c);
  s.add<PointMass>(y, 1.0);
  s.add<SpringDamper>(EndPoint::at(y), EndPoint::fixed(), 100.0, 0.0);
  ModalOptions o;
  o.dofs = {"y"};
  const ModalResult r = analyse(s, o);
  ASSERT_TRUE(r.ok()) << r.report();
  const auto real = of_kind(r, ModeKind::non_oscillatory);
  ASSERT_EQ(real.size(), 1u) << r.report();
  EXPECT_NEAR(real[0]->eigenvalue.real(), -mm.k_s / mm.c, kEig * mm.k_s / mm.c);
  EXPECT_TRUE(real[0]->internal_dominated);
  EXPECT_EQ(real[0]->internal_shape[0], cd(1.0, 0.0));
  EXPECT_EQ(real[0]->shape[0], cd(0.0, 0.0));
  EXPECT_NE(r.report().find("[internal variables]"), std::string::npos) << r.report();
  const auto osc = of_kind(r, ModeKind::oscillatory);
  ASSERT_EQ(osc.size(), 1u);
  EXPECT_FALSE(osc[0]->internal_dominated);
  EXPECT_NEAR(osc[0]->frequency_hz, 10.0 / (2.0 * kPi), kEig * 10.0);
}

TEST(ModalInternal, AlgebraicVariableIsCondensedBySchurComplement) {
  const double m = 3.0, k0 = 100.0, ka = 200.0;
  System s;
  const DofId x = s.add_dof("x");
  s.add<PointMass>(x, m);
  s.add<SpringDamper>(EndPoint::at(x), EndPoint::fixed(), k0, 0.0);
  s.add<AlgebraicSpring>(x, ka);
  const ModalResult r = analyse(s);
  ASSERT_TRUE(r.ok()) << r.report();
  EXPECT_EQ(r.linearised.num_algebraic_eliminated, 1);
  EXPECT_EQ(r.linearised.num_internal(), 0);
  EXPECT_NEAR(r.linearised.K(0, 0), k0 + ka, kEig * (k0 + ka));
  ASSERT_EQ(r.modes.size(), 1u);
  const double w = std::sqrt((k0 + ka) / m);
  EXPECT_NEAR(r.modes[0].frequency_hz, w / (2.0 * kPi), kEig * w);
  ASSERT_TRUE(r.undamped_computed);
  EXPECT_NEAR(r.undamped_modes[0].omega_squared, w * w, kEig * w * w);
}

// About a static equilibrium: a mass on a Hertz spring under gravity. The tangent stiffness
// at d = G (m g)^(2/3) is dH/dd = 3/2 d^(1/2) / G^(3/2) = 3/2 (m g)^(1/3) / G.
TEST(ModalInternal, LinearisedAboutAHertzStaticEquilibrium) {
  const double G = 4.42e-8, mass = 5750.0, g = 9.80665;
  System s;
  const DofId w = s.add_dof("wheel", -1e-6);
  s.add<PointMass>(w, mass, g);
  s.add<HertzSpring>(EndPoint::at(w), EndPoint::fixed(), G);
  Assembler a(s);
  State st(a);
  StaticOptions so;
  so.function_tolerance = 1e-9;  // N on 56 kN, as in static_test
  ASSERT_TRUE(solve_static_equilibrium(a, so, st.y, st.yp).ok());
  const ModalResult r = modal_analysis(a, 0.0, st.y, st.yp);
  ASSERT_TRUE(r.ok()) << r.report();
  const double k = 1.5 * std::cbrt(mass * g) / G;
  const double f = std::sqrt(k / mass) / (2.0 * kPi);  // about 76 Hz
  ASSERT_EQ(r.modes.size(), 1u);
  // The equilibrium is solved to 1e-9 N / 1.3e9 N/m: d to 1e-14 relative, k to half that.
  EXPECT_NEAR(r.modes[0].frequency_hz, f, kEig * f);
}

// --- refusals ---------------------------------------------------------------------------

TEST(ModalOptions, ValidateThemselvesAndNameTheRule) {
  std::string why;
  EXPECT_TRUE(ModalOptions{}.IsValid(&why)) << why;
  ModalOptions o;
  o.max_frequency_hz = std::nan("");
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("max_frequency_hz"), std::string::npos) << why;
  o = {};
  o.max_frequency_hz = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.zero_eigenvalue_threshold = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("zero_eigenvalue_threshold"), std::string::npos) << why;
  o = {};
  o.symmetry_tolerance = 1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("symmetry_tolerance"), std::string::npos) << why;
  o = {};
  o.dofs = {"a", "a"};
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("twice"), std::string::npos) << why;

  const Chain ch;
  System s = ch.build();
  o = {};
  o.dofs = {"m1", "bogie_yaw"};
  const ModalResult r = analyse(s, o);
  EXPECT_EQ(r.status, ModalStatus::invalid_options);
  EXPECT_NE(r.message.find("bogie_yaw"), std::string::npos) << r.message;
  EXPECT_TRUE(std::isnan(r.max_real_part));
  EXPECT_FALSE(r.stable());

  Assembler a(s);
  std::vector<double> y(3), yp(3);  // the system has 4 states
  const ModalResult bad = modal_analysis(a, 0.0, y, yp);
  EXPECT_EQ(bad.status, ModalStatus::invalid_options);
  EXPECT_NE(bad.message.find("size"), std::string::npos) << bad.message;
}

TEST(ModalRefusals, JacobianFailureAndIndexTwoAreReported) {
  {
    System s;
    const DofId x = s.add_dof("x");
    s.add<PointMass>(x, 1.0);
    s.add<FailingJacobian>(x);
    const ModalResult r = analyse(s);
    EXPECT_EQ(r.status, ModalStatus::evaluation_failure);
    EXPECT_NE(r.message.find("recoverable"), std::string::npos) << r.message;
  }
  {
    // A massless node on springs only: q_y is algebraic through a zero v column, index 2.
    System s;
    const DofId x = s.add_dof("x"), y = s.add_dof("y");
    s.add<PointMass>(x, 1.0);
    s.add<SpringDamper>(EndPoint::at(x), EndPoint::at(y), 10.0, 0.0);
    s.add<SpringDamper>(EndPoint::at(y), EndPoint::fixed(), 10.0, 0.0);
    const ModalResult r = analyse(s);
    EXPECT_EQ(r.status, ModalStatus::singular_system);
    EXPECT_NE(r.message.find("v of y"), std::string::npos) << r.message;
    EXPECT_NE(r.report().find("singular_system"), std::string::npos);
  }
}

TEST(ModalRefusals, AnEmptySystemHasNoModesAndIsNotAnError) {
  System s;
  const ModalResult r = analyse(s);
  EXPECT_TRUE(r.ok()) << r.report();
  EXPECT_TRUE(r.eigenvalues.empty());
  EXPECT_TRUE(r.modes.empty());
  EXPECT_FALSE(r.undamped_computed);
}

}  // namespace
}  // namespace railquake
