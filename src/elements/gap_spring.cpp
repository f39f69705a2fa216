#include "railquake/elements/gap_spring.h"

#include <cmath>
#include <stdexcept>

namespace railquake {

GapSpring::GapSpring(EndPoint a, EndPoint b, double gap, double k_free, double k_contact,
                     GapSide side, double c_contact)
    : Component({}, 0), ends_(std::move(a), std::move(b)), gap_(gap), k_free_(k_free),
      k_contact_(k_contact), c_contact_(c_contact), side_(side) {
  if (!(gap >= 0.0) || !std::isfinite(gap)) throw std::invalid_argument("gap must be >= 0");
  if (!(k_free >= 0.0) || !std::isfinite(k_free)) throw std::invalid_argument("k_free must be >= 0");
  if (!(k_contact > 0.0) || !std::isfinite(k_contact))
    throw std::invalid_argument("k_contact must be > 0");
  if (!(c_contact >= 0.0) || !std::isfinite(c_contact))
    throw std::invalid_argument("c_contact must be >= 0");
  set_dofs(ends_.dofs());
}

int GapSpring::num_roots() const { return side_ == GapSide::both ? 2 : 1; }

void GapSpring::roots(const LocalState& s, std::span<double> g) const {
  const double d = ends_.relative_displacement(s);
  switch (side_) {
    case GapSide::both: g[0] = d - gap_; g[1] = d + gap_; break;
    case GapSide::positive: g[0] = d - gap_; break;
    case GapSide::negative: g[0] = d + gap_; break;
  }
}

void GapSpring::law(double d, double w, double& f, double& dfdd, double& dfdw) const {
  f = k_free_ * d;
  dfdd = k_free_;
  dfdw = 0.0;
  const bool pos = side_ != GapSide::negative && d > gap_;
  const bool neg = side_ != GapSide::positive && d < -gap_;
  if (pos || neg) {
    f += k_contact_ * (pos ? d - gap_ : d + gap_) + c_contact_ * w;
    dfdd += k_contact_;
    dfdw = c_contact_;
  }
}

double GapSpring::force(const LocalState& s) const {
  double f, a, b;
  law(ends_.relative_displacement(s), ends_.relative_velocity(s), f, a, b);
  return f;
}

EvalStatus GapSpring::DoResidual(const LocalState& s, LocalVector r) const {
  const double f = force(s);
  if (ends_.local_a >= 0) r[ends_.local_a] += f;
  if (ends_.local_b >= 0) r[ends_.local_b] -= f;
  return EvalStatus::ok;
}

EvalStatus GapSpring::DoJacobian(const LocalState& s, double, LocalMatrix J) const {
  double f, dfdd, dfdw;
  law(ends_.relative_displacement(s), ends_.relative_velocity(s), f, dfdd, dfdw);
  const int nd = num_dofs(), la = ends_.local_a, lb = ends_.local_b;
  for (int row : {la, lb}) {
    if (row < 0) continue;
    const double sign = row == la ? 1.0 : -1.0;
    if (la >= 0) { J(row, la) += sign * dfdd; J(row, nd + la) += sign * dfdw; }
    if (lb >= 0) { J(row, lb) -= sign * dfdd; J(row, nd + lb) -= sign * dfdw; }
  }
  return EvalStatus::ok;
}

}  // namespace railquake
