// Finite-difference check of analytic Jacobians (in the spirit of ceres::GradientChecker):
// central differences of the residual with respect to y and y', combined as
// J_fd = dF/dy + cj dF/dy', compared entry by entry with the analytic J by the row-scaled
// criterion |J(i,j) - J_fd(i,j)| <= tolerance * max(1, max_j |J(i,j)|, max_j |J_fd(i,j)|)
// (scaled by the row's largest entry, so that round-off in large rows does not flag small
// entries; a missing entry or a wrong sign shows at full size).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "railquake/system/assembler.h"
#include "railquake/system/component.h"

namespace railquake {

struct JacobianCheckOptions {
  double relative_step = 1e-6;   // h_i = max(absolute_step, relative_step * |x_i|)
  double absolute_step = 1e-8;   // floor of h_i
  double tolerance = 1e-6;       // on the row-scaled error
};

struct JacobianCheckResult {
  bool ok = true;
  double max_error = 0.0;        // row-scaled
  int worst_row = -1, worst_col = -1;
  double analytic = 0.0, numeric = 0.0;
  Eigen::MatrixXd J_analytic, J_numeric;
  std::string report() const;
};

// Local check of one component at a local state (vectors in the component's local order:
// y_local = [q, v, z], yp_local likewise).
JacobianCheckResult check_component_jacobian(const Component& c, double t,
                                             const Eigen::VectorXd& y_local,
                                             const Eigen::VectorXd& yp_local, double cj,
                                             const JacobianCheckOptions& options = {});

// Whole assembled system: checks the CSC Jacobian (pattern included: an entry missing from
// the pattern shows as a numeric value where the analytic one is zero).
JacobianCheckResult check_system_jacobian(Assembler& a, double t, const Eigen::VectorXd& y,
                                          const Eigen::VectorXd& yp, double cj,
                                          const JacobianCheckOptions& options = {});

}  // namespace railquake
