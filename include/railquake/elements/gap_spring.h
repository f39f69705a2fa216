// Bi-linear gap spring (a stopper). With d = u_a - u_b the relative displacement,
//   f(d) = k_free d                                   for |d| <= gap
//        = k_free d + k_contact (d - gap)             for d > gap   (side positive/both)
//        = k_free d + k_contact (d + gap)             for d < -gap  (side negative/both)
// and a contact damper c_contact d' while in contact. Force on a is -f, on b is +f.
// Root functions d - gap and d + gap are signed and change sign at each closing/opening.
#pragma once

#include "railquake/elements/end_point.h"

namespace railquake {

enum class GapSide { both, positive, negative };

class GapSpring final : public Component {
 public:
  GapSpring(EndPoint a, EndPoint b, double gap, double k_free, double k_contact,
            GapSide side = GapSide::both, double c_contact = 0.0);
  std::string_view type_name() const override { return "gap_spring"; }
  int num_roots() const override;
  void roots(const LocalState& s, std::span<double> g) const override;
  double force(const LocalState& s) const;

 protected:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override;
  EvalStatus DoJacobian(const LocalState& s, double cj, LocalMatrix J) const override;

 private:
  // f and df/dd, df/dd' at relative displacement d and velocity w.
  void law(double d, double w, double& f, double& dfdd, double& dfdw) const;
  TwoEnds ends_;
  double gap_, k_free_, k_contact_, c_contact_;
  GapSide side_;
};

}  // namespace railquake
