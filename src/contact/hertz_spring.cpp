#include "railquake/contact/hertz_spring.h"

#include <cmath>
#include <stdexcept>

namespace railquake {

HertzSpring::HertzSpring(EndPoint a, EndPoint b, double G, double offset, double max_compression)
    : Component({}, 0), ends_(std::move(a), std::move(b)), G_(G), offset_(offset),
      max_compression_(max_compression) {
  if (!(G > 0.0) || !std::isfinite(G)) throw std::invalid_argument("G must be > 0");
  if (!std::isfinite(offset)) throw std::invalid_argument("offset must be finite");
  if (!(max_compression > 0.0)) throw std::invalid_argument("max_compression must be > 0");
  set_dofs(ends_.dofs());
}

double HertzSpring::force_at(double G, double d) { return d > 0.0 ? std::pow(d / G, 1.5) : 0.0; }

double HertzSpring::compression(const LocalState& s) const {
  return -ends_.relative_displacement(s) + offset_;  // u_b - u_a + offset
}

double HertzSpring::force(const LocalState& s) const { return force_at(G_, compression(s)); }

void HertzSpring::roots(const LocalState& s, std::span<double> g) const { g[0] = compression(s); }

EvalStatus HertzSpring::DoResidual(const LocalState& s, LocalVector r) const {
  const double d = compression(s);
  if (d > max_compression_) return EvalStatus::recoverable;  // non-physical penetration
  const double H = force_at(G_, d);  // pushes a up (+), b down
  if (ends_.local_a >= 0) r[ends_.local_a] -= H;
  if (ends_.local_b >= 0) r[ends_.local_b] += H;
  return EvalStatus::ok;
}

EvalStatus HertzSpring::DoJacobian(const LocalState& s, double, LocalMatrix J) const {
  const double d = compression(s);
  // dH/dd = 3/2 d^(1/2) / G^(3/2); dd/du_a = -1, dd/du_b = +1
  const double k = d > 0.0 ? 1.5 * std::sqrt(d) / std::pow(G_, 1.5) : 0.0;
  const int la = ends_.local_a, lb = ends_.local_b;
  if (la >= 0) {
    J(la, la) += k;
    if (lb >= 0) J(la, lb) -= k;
  }
  if (lb >= 0) {
    J(lb, lb) += k;
    if (la >= 0) J(lb, la) -= k;
  }
  return EvalStatus::ok;
}

}  // namespace railquake
