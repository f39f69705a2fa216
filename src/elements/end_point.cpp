#include "railquake/elements/end_point.h"

#include <stdexcept>

namespace railquake {

TwoEnds::TwoEnds(EndPoint a_in, EndPoint b_in) : a(std::move(a_in)), b(std::move(b_in)) {
  if (!a.is_dof() && !b.is_dof())
    throw std::invalid_argument("an element needs at least one end on a DOF");
  if (a.is_dof() && b.is_dof() && a.dof == b.dof)
    throw std::invalid_argument("an element cannot connect a DOF to itself");
  int next = 0;
  if (a.is_dof()) local_a = next++;
  if (b.is_dof()) local_b = next++;
}

std::vector<DofId> TwoEnds::dofs() const {
  std::vector<DofId> d;
  if (a.is_dof()) d.push_back(a.dof);
  if (b.is_dof()) d.push_back(b.dof);
  return d;
}

double TwoEnds::relative_displacement(const LocalState& s) const {
  const double ua = local_a >= 0 ? s.q[local_a] : a.ground_displacement(s.t);
  const double ub = local_b >= 0 ? s.q[local_b] : b.ground_displacement(s.t);
  return ua - ub;
}

double TwoEnds::relative_velocity(const LocalState& s) const {
  const double va = local_a >= 0 ? s.v[local_a] : a.ground_velocity(s.t);
  const double vb = local_b >= 0 ? s.v[local_b] : b.ground_velocity(s.t);
  return va - vb;
}

}  // namespace railquake
