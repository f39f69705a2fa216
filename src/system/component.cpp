#include "railquake/system/component.h"

#include <stdexcept>
#include <string>

namespace railquake {

namespace {
std::logic_error component_error(const Component& c, const char* what) {
  return std::logic_error(std::string(c.type_name()) + " '" + c.name() + "': " + what);
}
void require(bool ok, const Component& c, const char* what) {
  if (!ok) throw component_error(c, what);
}
}  // namespace

void Component::fail_arguments(const char* what) const { throw component_error(*this, what); }

EvalStatus Component::residual(const LocalState& s, LocalVector r) const {
  check_residual_arguments(s, r.size());
  r.setZero();
  return DoResidual(s, r);
}

EvalStatus Component::residual_on_zeroed(const LocalState& s, LocalVector r) const {
  check_residual_arguments(s, r.size());
#ifndef NDEBUG
  for (Eigen::Index i = 0; i < r.size(); ++i) require(r[i] == 0.0, *this, "residual_on_zeroed: r is not zero");
#endif
  return DoResidual(s, r);
}

EvalStatus Component::jacobian(const LocalState& s, double cj, LocalMatrix J) const {
  check_state_sizes(s);
  require(J.rows() == num_rows() && J.cols() == num_cols(), *this,
          "local Jacobian has the wrong size");
  J.setZero();
  return DoJacobian(s, cj, J);
}

std::vector<std::pair<int, int>> Component::jacobian_structure() const {
  std::vector<std::pair<int, int>> all;
  all.reserve(static_cast<std::size_t>(num_rows()) * num_cols());
  for (int c = 0; c < num_cols(); ++c)
    for (int r = 0; r < num_rows(); ++r) all.emplace_back(r, c);
  return all;
}

}  // namespace railquake
