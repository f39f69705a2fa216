// Hertz contact spring (model.md section 2, paper Eq. 2-3): with compression
//   d = (u_b - u_a) + offset  (a above b: a moving down into b compresses it),
// the contact force pushing a up and b down is H(d) = (d / G)^(3/2) for d > 0, 0 otherwise
// (lift-off). Root function: d, signed. A penetration beyond max_compression is
// non-physical and returns EvalStatus::recoverable so the integrator cuts the step.
#pragma once

#include "railquake/elements/end_point.h"

namespace railquake {

class HertzSpring final : public Component {
 public:
  HertzSpring(EndPoint a, EndPoint b, double G, double offset = 0.0,
              double max_compression = 0.01);
  std::string_view type_name() const override { return "hertz_spring"; }
  int num_roots() const override { return 1; }
  void roots(const LocalState& s, std::span<double> g) const override;
  double compression(const LocalState& s) const;
  double force(const LocalState& s) const;
  static double force_at(double G, double d);

 protected:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override;
  EvalStatus DoJacobian(const LocalState& s, double cj, LocalMatrix J) const override;

 private:
  TwoEnds ends_;
  double G_, offset_, max_compression_;
};

}  // namespace railquake
