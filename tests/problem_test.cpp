// The problem interface (problem/problem.h) and its C API (c/railquake.h), on catalogue
// problems (benchmarks/problems): consistent initial values, the iteration matrix against
// central differences of the residual, the explicit form, the C path equal to the C++ path
// bit for bit, a built-in solve against Fryba's closed form, and every kind of bad input
// giving its code and message.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "railquake/c/railquake.h"
#include "railquake/problem/problem.h"

namespace railquake {
namespace {

using Code = ProblemError::Code;

std::vector<double> copy(std::span<const double> s) { return {s.begin(), s.end()}; }

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// The CSC values of J = dF/dy + cj dF/dy' against central differences of F, column by
// column; returns max |J - J_fd| / (1 + max |J|).
double jacobian_mismatch(Problem& p, double t, const std::vector<double>& y, const std::vector<double>& yp, double cj,
                         double rel_step) {
  const auto n = static_cast<std::size_t>(p.size());
  std::vector<double> values(static_cast<std::size_t>(p.nnz()));
  EXPECT_EQ(p.jacobian(t, y, yp, cj, values), EvalStatus::ok);
  std::vector<double> dense(n * n, 0.0);
  for (std::size_t j = 0; j < n; ++j)
    for (auto k = p.col_ptr()[j]; k < p.col_ptr()[j + 1]; ++k)
      dense[j * n + static_cast<std::size_t>(p.row_index()[static_cast<std::size_t>(k)])] += values[static_cast<std::size_t>(k)];
  double worst = 0.0, scale = 1.0 + max_abs(values);
  std::vector<double> Fp(n), Fm(n), yy = y, yyp = yp;
  for (std::size_t j = 0; j < n; ++j) {
    const double h = rel_step * (1.0 + std::abs(y[j]));
    // d/dy_j + cj d/dy'_j: perturb y_j by h and y'_j by cj h together.
    yy[j] = y[j] + h;
    yyp[j] = yp[j] + cj * h;
    p.residual(t, yy, yyp, Fp);
    yy[j] = y[j] - h;
    yyp[j] = yp[j] - cj * h;
    p.residual(t, yy, yyp, Fm);
    yy[j] = y[j];
    yyp[j] = yp[j];
    for (std::size_t i = 0; i < n; ++i) worst = std::max(worst, std::abs((Fp[i] - Fm[i]) / (2 * h) - dense[j * n + i]));
  }
  return worst / scale;
}

TEST(Problem, TheCatalogueHasItsSixProblems) {
  const std::vector<std::string> names = Problem::catalogue();
  for (const char* n : {"car_derailment", "car_flange", "coupled_sub_case", "fryba", "rocking_block", "yielding_block"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
}

// Fryba's beam: linear, from rest, the force entering at t = 0. y'0 must make F vanish
// (the force's load at t0 is balanced by the inertia it starts).
TEST(Problem, FrybaOpensWithConsistentInitialValuesAndItsObservables) {
  Problem p = Problem::open("fryba");
  EXPECT_EQ(p.name(), "fryba");
  EXPECT_EQ(p.t0(), 0.0);
  EXPECT_NEAR(p.t_end(), 1.22969973672007, 1e-14);
  std::vector<double> F(static_cast<std::size_t>(p.size()));
  ASSERT_EQ(p.residual(p.t0(), p.y0(), p.yp0(), F), EvalStatus::ok);
  // 1e-9 (1 + |F(y'=0)|): the consistency test of problem.h; the force is 56.4 kN.
  EXPECT_LE(max_abs(F), 1e-9 * (1.0 + 56400.0));
  ASSERT_EQ(p.observable_names().size(), 3u);
  EXPECT_EQ(p.observable_names()[1], "beam.w20");
  for (double id : p.ids()) EXPECT_EQ(id, 1.0);
}

// The iteration matrix against central differences at a state inside the run where the
// contacts are active: 1e-6 of the matrix's largest entry. The step is chosen per problem
// below the scale on which its residual bends: a Hertz corner of the rocking block sinks
// only ~1e-7 m under the block's weight (G 1e-10), so its step is 1e-10 (measured at this
// state: mismatch 5e-6 at a step of 1e-9, truncation on the Hertz curvature; 2e-7 at 1e-10;
// 1e-5 at 1e-11, roundoff); the wheels' Hertz compression is ~1e-4 m (step 1e-8); the beam
// is linear (1e-7).
TEST(Problem, TheIterationMatrixMatchesCentralDifferences) {
  for (const auto& [name, step] : {std::pair{"fryba", 1e-7}, {"rocking_block", 1e-10}, {"car_flange", 1e-8}}) {
    SCOPED_TRACE(name);
    Problem p = Problem::open(name);
    SolveRequest r;
    r.options = {{"t_end", p.t0() + 0.3 * (p.t_end() - p.t0())}};
    const ProblemSolution s = p.solve(r);
    ASSERT_TRUE(s.summary.ok()) << s.summary.message;
    const std::vector<double>& y = s.y.back();
    std::vector<double> yp(y.size());
    // y' of the state: a consistent one from the explicit form.
    p.rhs(s.t.back(), y, yp);
    for (double cj : {0.0, 1e3})
      EXPECT_LT(jacobian_mismatch(p, s.t.back(), y, yp, cj, step), 1e-6) << "cj = " << cj;
  }
}

// The explicit form: F(t, y, f(t, y)) = 0 and df/dy against central differences of f, at
// the rocking block's state at 0.36 s (on one corner; step 1e-10 as above).
TEST(Problem, TheExplicitFormSolvesTheResidual) {
  Problem p = Problem::open("rocking_block");
  SolveRequest r;
  r.options = {{"t_end", 0.36}};
  const ProblemSolution s = p.solve(r);
  ASSERT_TRUE(s.summary.ok()) << s.summary.message;
  const auto n = static_cast<std::size_t>(p.size());
  const double t = s.t.back();
  std::vector<double> y = s.y.back(), yp(n), F(n);
  p.rhs(t, y, yp);
  p.residual(t, y, yp, F);
  std::vector<double> F0(n), zero(n, 0.0);
  p.residual(t, y, zero, F0);
  // The check of Problem::rhs: |F| <= 1e-9 (1 + |F(y' = 0)|).
  EXPECT_LE(max_abs(F), 1e-9 * (1.0 + max_abs(F0)));
  Eigen::MatrixXd J;
  p.rhs_jacobian(t, y, J);
  std::vector<double> fp(n), fm(n);
  double worst = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const double h = 1e-10 * (1.0 + std::abs(y[j]));
    std::vector<double> a = y, b = y;
    a[j] += h;
    b[j] -= h;
    p.rhs(t, a, fp);
    p.rhs(t, b, fm);
    for (std::size_t i = 0; i < n; ++i)
      worst = std::max(worst, std::abs((fp[i] - fm[i]) / (2 * h) - J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j))));
  }
  EXPECT_LT(worst / (1.0 + J.cwiseAbs().maxCoeff()), 1e-6);
}

// Fryba's series at midspan (eq. 1.30, undamped, 400 terms) against IDA at the model's rtol
// 1e-6 on the 40-element beam: the spatial error of 40 elements at midspan is 1.5e-4 of the
// peak (benchmarks/README.md, fe_floor); 1e-3 leaves room for the time error at rtol 1e-6.
TEST(Problem, AFrybaSolveMatchesTheClosedForm) {
  Problem p = Problem::open("fryba");
  SolveRequest r;
  const ProblemSolution s = p.solve(r);
  ASSERT_TRUE(s.summary.ok()) << s.summary.message;
  const double L = 25.0, EI = 6.3654e6, mu = 60.8, P = 56400.0, a = 0.5, pi = std::numbers::pi;
  const double w1 = (pi / L) * (pi / L) * std::sqrt(EI / mu), w = a * w1, v0 = 2 * P * L * L * L / (std::pow(pi, 4) * EI);
  double err = 0.0, peak = 0.0;
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    double series = 0.0;
    for (int j = 1; j <= 400; j += 2) {
      const double jj = static_cast<double>(j) * j;
      series += (std::sin(j * w * s.t[k]) - (a / j) * std::sin(jj * w1 * s.t[k])) * ((j % 4 == 1) ? 1.0 : -1.0) /
                (jj * (jj - a * a));
    }
    peak = std::max(peak, std::abs(v0 * series));
    err = std::max(err, std::abs(s.observables[k][1] - v0 * series));
  }
  EXPECT_GT(peak, 0.01);
  EXPECT_LT(err / peak, 1e-3);
  EXPECT_GT(s.summary.steps, 0);
}

// solve() integrates a fresh copy: the caller's history is not touched, and reset() is the
// state at t0 again.
TEST(Problem, SolveLeavesTheCallersProblemAlone) {
  Problem p = Problem::open("yielding_block");
  const std::vector<double> y0 = copy(p.y0());
  SolveRequest r;
  r.options = {{"t_end", 2.0}};
  const ProblemSolution a = p.solve(r), b = p.solve(r);
  ASSERT_TRUE(a.summary.ok());
  EXPECT_EQ(a.y.back(), b.y.back());  // deterministic, and no history carried between runs
  EXPECT_EQ(copy(p.y0()), y0);
  p.reset();
  EXPECT_EQ(copy(p.y0()), y0);
}

TEST(Problem, BadInputGivesItsCodeAndMessage) {
  auto code_of = [](auto&& f) {
    try {
      f();
    } catch (const ProblemError& e) {
      return std::make_pair(e.code(), std::string(e.what()));
    }
    return std::make_pair(Code::bad_input, std::string("no error"));
  };
  auto [c1, m1] = code_of([] { Problem::open("/nonexistent/model.yaml"); });
  EXPECT_EQ(c1, Code::bad_input);
  EXPECT_NE(m1.find("/nonexistent/model.yaml"), std::string::npos) << m1;
  // A device is refused by the readers' rule, not read (reading /dev/zero never ends).
  auto [c1b, m1b] = code_of([] { Problem::open("/dev/zero"); });
  EXPECT_EQ(c1b, Code::bad_input);
  EXPECT_NE(m1b.find("not a regular file"), std::string::npos) << m1b;
  auto [c2, m2] = code_of([] { Problem::open("no_such_problem"); });
  EXPECT_EQ(c2, Code::bad_input);
  EXPECT_NE(m2.find("fryba"), std::string::npos) << m2;  // names what the catalogue has

  // A catalogue entry with an unknown key: the reader's file:line:column and rule.
  const std::string dir = ::testing::TempDir() + "/railquake_problem_entry";
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir + "/problem.yaml");
    f << "problem: coupled_sub_case\nname: x\nline: " << RAILQUAKE_SOURCE_DIR
      << "/models/line_6300.csv\nmotion: {synthesis: " << RAILQUAKE_SOURCE_DIR
      << "/models/motions/l2_spectrum_II_g2.yaml, seed: 1}\nsub_case: 1\ncar: 8\n";
  }
  auto [c3, m3] = code_of([&] { Problem::open(dir + "/problem.yaml"); });
  EXPECT_EQ(c3, Code::bad_input);
  EXPECT_NE(m3.find("problem.yaml:6:1"), std::string::npos) << m3;
  EXPECT_NE(m3.find("car"), std::string::npos) << m3;

  Problem p = Problem::open("rocking_block");
  const auto n = static_cast<std::size_t>(p.size());
  std::vector<double> y = copy(p.y0()), yp = copy(p.yp0()), F(n), short_y(n - 1);
  auto [c4, m4] = code_of([&] { p.residual(0.0, short_y, yp, F); });
  EXPECT_EQ(c4, Code::bad_argument);
  EXPECT_NE(m4.find("size"), std::string::npos) << m4;
  y[1] = std::nan("");
  auto [c5, m5] = code_of([&] { p.residual(0.0, y, yp, F); });
  EXPECT_EQ(c5, Code::bad_argument);
  EXPECT_NE(m5.find("y[1] is not finite"), std::string::npos) << m5;
  SolveRequest r;
  r.options = {{"step", 1e-3}};  // a Newmark option asked of IDA
  auto [c6, m6] = code_of([&] { p.solve(r); });
  EXPECT_EQ(c6, Code::bad_argument);
  EXPECT_NE(m6.find("'step' is not an option of ida"), std::string::npos) << m6;
  r.integrator = "rk4";
  auto [c7, m7] = code_of([&] { p.solve(r); });
  EXPECT_EQ(c7, Code::bad_argument);
  r.integrator = "ida";
  r.options = {{"rtol", -1.0}};
  auto [c8, m8] = code_of([&] { p.solve(r); });
  EXPECT_EQ(c8, Code::bad_argument);
  EXPECT_NE(m8.find("rtol"), std::string::npos) << m8;
}

// The C API returns what the C++ interface does, bit for bit, and errors as codes.
TEST(ProblemCApi, EqualsTheCppInterfaceBitForBit) {
  rq_problem* c = nullptr;
  ASSERT_EQ(rq_problem_open("car_flange", &c), RQ_OK) << rq_last_error();
  Problem p = Problem::open("car_flange");
  const auto n = static_cast<std::size_t>(p.size());
  ASSERT_EQ(rq_size(c), p.size());
  std::vector<double> y(n), yp(n), ids(n);
  ASSERT_EQ(rq_initial_values(c, y.data(), yp.data(), ids.data()), RQ_OK);
  EXPECT_EQ(y, copy(p.y0()));
  EXPECT_EQ(yp, copy(p.yp0()));
  EXPECT_EQ(ids, copy(p.ids()));
  // A state off equilibrium: every contact and spring contributes.
  for (std::size_t k = 0; k < n; ++k) y[k] += 1e-4 * std::sin(1.0 + static_cast<double>(k));
  std::vector<double> Fc(n), Fp(n);
  ASSERT_EQ(rq_residual(c, 0.1, y.data(), yp.data(), Fc.data()), RQ_OK);
  p.residual(0.1, y, yp, Fp);
  EXPECT_EQ(Fc, Fp);
  ASSERT_EQ(rq_nnz(c), p.nnz());
  std::vector<int64_t> cp(n + 1), ri(static_cast<std::size_t>(p.nnz()));
  ASSERT_EQ(rq_jacobian_pattern(c, cp.data(), ri.data()), RQ_OK);
  EXPECT_TRUE(std::equal(cp.begin(), cp.end(), p.col_ptr().begin()));
  EXPECT_TRUE(std::equal(ri.begin(), ri.end(), p.row_index().begin()));
  std::vector<double> Jc(ri.size()), Jp(ri.size());
  ASSERT_EQ(rq_jacobian(c, 0.1, y.data(), yp.data(), 250.0, Jc.data()), RQ_OK);
  p.jacobian(0.1, y, yp, 250.0, Jp);
  EXPECT_EQ(Jc, Jp);
  const int m = rq_num_observables(c);
  ASSERT_EQ(m, static_cast<int>(p.observable_names().size()));
  EXPECT_STREQ(rq_observable_name(c, 0), p.observable_names()[0].c_str());
  EXPECT_EQ(rq_observable_name(c, m), nullptr);
  std::vector<double> oc(static_cast<std::size_t>(m)), op(oc.size());
  ASSERT_EQ(rq_observe(c, 0.1, y.data(), yp.data(), oc.data()), RQ_OK);
  p.observe(0.1, y, yp, op);
  EXPECT_EQ(oc, op);
  std::vector<double> gc(static_cast<std::size_t>(rq_num_roots(c))), gp(gc.size());
  ASSERT_EQ(rq_roots(c, 0.1, y.data(), yp.data(), gc.data()), RQ_OK);
  p.roots(0.1, y, yp, gp);
  EXPECT_EQ(gc, gp);
  int restart = -1, changed = -1;
  ASSERT_EQ(rq_accept_step(c, 0.1, y.data(), yp.data(), &restart, &changed), RQ_OK);
  EXPECT_TRUE(restart == 0 || restart == 1);
  EXPECT_TRUE(changed == 0 || changed == 1);

  // Errors: codes and the library's messages; nothing thrown through C.
  y[0] = INFINITY;
  EXPECT_EQ(rq_residual(c, 0.1, y.data(), yp.data(), Fc.data()), RQ_BAD_ARGUMENT);
  EXPECT_NE(std::string(rq_last_error()).find("y[0] is not finite"), std::string::npos) << rq_last_error();
  EXPECT_EQ(rq_residual(c, 0.1, nullptr, yp.data(), Fc.data()), RQ_BAD_ARGUMENT);
  EXPECT_NE(std::string(rq_last_error()).find("null"), std::string::npos);
  EXPECT_EQ(rq_residual(nullptr, 0.1, y.data(), yp.data(), Fc.data()), RQ_BAD_ARGUMENT);
  rq_problem_free(c);
  rq_problem* bad = nullptr;
  EXPECT_EQ(rq_problem_open("/nonexistent/x.yaml", &bad), RQ_BAD_INPUT);
  EXPECT_EQ(bad, nullptr);
  EXPECT_NE(std::string(rq_last_error()).find("/nonexistent/x.yaml"), std::string::npos);
  rq_problem_free(nullptr);  // like free(NULL)
}

}  // namespace
}  // namespace railquake
