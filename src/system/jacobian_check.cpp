#include "railquake/system/jacobian_check.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace railquake {
namespace {

using ResidualFn = std::function<void(const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::VectorXd&)>;

// J_fd(:, j) = [F(y + h e_j) - F(y - h e_j)] / 2h + cj [F(yp + h e_j) - F(yp - h e_j)] / 2h
Eigen::MatrixXd central_differences(const ResidualFn& F, const Eigen::VectorXd& y,
                                    const Eigen::VectorXd& yp, double cj, int rows,
                                    const JacobianCheckOptions& o) {
  const int n = static_cast<int>(y.size());
  Eigen::MatrixXd J(rows, n);
  Eigen::VectorXd fp(rows), fm(rows);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd yy = y;
    const double hy = std::max(o.absolute_step, o.relative_step * std::abs(y[j]));
    yy[j] = y[j] + hy; F(yy, yp, fp);
    yy[j] = y[j] - hy; F(yy, yp, fm);
    J.col(j) = (fp - fm) / (2.0 * hy);
    Eigen::VectorXd pp = yp;
    const double hp = std::max(o.absolute_step, o.relative_step * std::abs(yp[j]));
    pp[j] = yp[j] + hp; F(y, pp, fp);
    pp[j] = yp[j] - hp; F(y, pp, fm);
    J.col(j) += cj * (fp - fm) / (2.0 * hp);
  }
  return J;
}

JacobianCheckResult compare(Eigen::MatrixXd Ja, Eigen::MatrixXd Jn, double tol) {
  JacobianCheckResult r;
  for (int i = 0; i < Ja.rows(); ++i) {
    const double scale = std::max({1.0, Ja.row(i).cwiseAbs().maxCoeff(), Jn.row(i).cwiseAbs().maxCoeff()});
    for (int j = 0; j < Ja.cols(); ++j) {
      const double e = std::abs(Ja(i, j) - Jn(i, j)) / scale;
      if (e > r.max_error) {
        r.max_error = e;
        r.worst_row = i;
        r.worst_col = j;
        r.analytic = Ja(i, j);
        r.numeric = Jn(i, j);
      }
    }
  }
  r.ok = r.max_error <= tol;
  r.J_analytic = std::move(Ja);
  r.J_numeric = std::move(Jn);
  return r;
}

}  // namespace

std::string JacobianCheckResult::report() const {
  std::ostringstream s;
  s << (ok ? "ok" : "MISMATCH") << ": max row-scaled error " << max_error;
  if (worst_row >= 0)
    s << " at (" << worst_row << ", " << worst_col << "): analytic " << analytic
      << ", finite difference " << numeric;
  return s.str();
}

JacobianCheckResult check_component_jacobian(const Component& c, double t,
                                             const Eigen::VectorXd& y, const Eigen::VectorXd& yp,
                                             double cj, const JacobianCheckOptions& o) {
  if (y.size() != c.num_cols() || yp.size() != c.num_cols())
    throw std::invalid_argument("check_component_jacobian: local state has the wrong size");
  const std::size_t nd = c.num_dofs(), nz = c.num_internal();
  auto state = [&](const Eigen::VectorXd& yy, const Eigen::VectorXd& pp) {
    LocalState s;
    s.t = t;
    std::span<const double> a(yy.data(), yy.size()), b(pp.data(), pp.size());
    s.q = a.subspan(0, nd); s.v = a.subspan(nd, nd); s.z = a.subspan(2 * nd, nz);
    s.qp = b.subspan(0, nd); s.vp = b.subspan(nd, nd); s.zp = b.subspan(2 * nd, nz);
    return s;
  };
  ResidualFn F = [&](const Eigen::VectorXd& yy, const Eigen::VectorXd& pp, Eigen::VectorXd& r) {
    r.resize(c.num_rows());
    c.residual(state(yy, pp), r);
  };
  Eigen::MatrixXd Ja(c.num_rows(), c.num_cols());
  c.jacobian(state(y, yp), cj, Ja);
  // Entries outside the declared structure are not assembled: zero them.
  Eigen::MatrixXd Js = Eigen::MatrixXd::Zero(Ja.rows(), Ja.cols());
  for (auto [r, col] : c.jacobian_structure()) Js(r, col) = Ja(r, col);
  return compare(Js, central_differences(F, y, yp, cj, c.num_rows(), o), o.tolerance);
}

JacobianCheckResult check_system_jacobian(Assembler& a, double t, const Eigen::VectorXd& y,
                                          const Eigen::VectorXd& yp, double cj,
                                          const JacobianCheckOptions& o) {
  const int n = static_cast<int>(a.size());
  ResidualFn F = [&](const Eigen::VectorXd& yy, const Eigen::VectorXd& pp, Eigen::VectorXd& r) {
    r.resize(n);
    a.residual(t, std::span<const double>(yy.data(), n), std::span<const double>(pp.data(), n),
               std::span<double>(r.data(), n));
  };
  Eigen::MatrixXd Ja;
  a.jacobian_dense(t, std::span<const double>(y.data(), n), std::span<const double>(yp.data(), n),
                   cj, Ja);
  return compare(Ja, central_differences(F, y, yp, cj, n, o), o.tolerance);
}

}  // namespace railquake
