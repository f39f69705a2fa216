// Wheel/rail contact geometry of one wheel (model.md section 2): as a function of
// eta = the wheel's lateral displacement relative to its rail, positive towards the wheel's
// own flange, the change of rolling radius dr(eta) (e_z0(y) of paper Eq. 2-3) and the
// contact angle. A conical tread has dr = gamma eta and angle atan(gamma); a table from a
// real profile pair plugs in through the same interface.
#pragma once

#include <memory>
#include <vector>

namespace railquake {

struct ContactPoint {
  double radius_change = 0.0;        // dr [m]
  double radius_change_slope = 0.0;  // d(dr)/d(eta)
  double angle = 0.0;                // contact angle [rad], > 0 leaning towards the flange
  double angle_slope = 0.0;          // d(angle)/d(eta) [rad/m]
};

class ContactGeometry {
 public:
  virtual ~ContactGeometry() = default;
  virtual ContactPoint at(double eta) const = 0;
};

// Conical tread of gradient gamma (1/40 for the default; an arc tread behaves like about
// 1/16 near centre, parameters.md).
std::shared_ptr<const ContactGeometry> make_conical_tread(double gamma);

// Piecewise-linear table of dr and angle over increasing eta; held at the end values
// outside (slopes zero there). Kinks at the table points are not event functions: use a
// fine table.
std::shared_ptr<const ContactGeometry> make_tabulated_geometry(std::vector<double> eta,
                                                               std::vector<double> radius_change,
                                                               std::vector<double> angle);

}  // namespace railquake
