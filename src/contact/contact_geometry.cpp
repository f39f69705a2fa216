#include "railquake/contact/contact_geometry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace railquake {
namespace {

class Conical final : public ContactGeometry {
 public:
  explicit Conical(double gamma) : gamma_(gamma), angle_(std::atan(gamma)) {}
  ContactPoint at(double eta) const override { return {gamma_ * eta, gamma_, angle_, 0.0}; }

 private:
  double gamma_, angle_;
};

class Tabulated final : public ContactGeometry {
 public:
  Tabulated(std::vector<double> e, std::vector<double> r, std::vector<double> a)
      : e_(std::move(e)), r_(std::move(r)), a_(std::move(a)) {}
  ContactPoint at(double eta) const override {
    if (eta <= e_.front()) return {r_.front(), 0.0, a_.front(), 0.0};
    if (eta >= e_.back()) return {r_.back(), 0.0, a_.back(), 0.0};
    const std::size_t i =
        static_cast<std::size_t>(std::upper_bound(e_.begin(), e_.end(), eta) - e_.begin()) - 1;
    const double h = e_[i + 1] - e_[i], s = (eta - e_[i]) / h;
    const double dr = (r_[i + 1] - r_[i]) / h, da = (a_[i + 1] - a_[i]) / h;
    return {r_[i] + s * (r_[i + 1] - r_[i]), dr, a_[i] + s * (a_[i + 1] - a_[i]), da};
  }

 private:
  std::vector<double> e_, r_, a_;
};

}  // namespace

std::shared_ptr<const ContactGeometry> make_conical_tread(double gamma) {
  if (!(gamma >= 0.0 && gamma < 1.0)) throw std::invalid_argument("tread gradient must be in [0, 1)");
  return std::make_shared<Conical>(gamma);
}

std::shared_ptr<const ContactGeometry> make_tabulated_geometry(std::vector<double> eta,
                                                               std::vector<double> radius_change,
                                                               std::vector<double> angle) {
  if (eta.size() < 2 || eta.size() != radius_change.size() || eta.size() != angle.size())
    throw std::invalid_argument("contact table needs >= 2 rows of eta, radius_change, angle");
  for (std::size_t i = 0; i < eta.size(); ++i) {
    if (!std::isfinite(eta[i]) || !std::isfinite(radius_change[i]) || !std::isfinite(angle[i]))
      throw std::invalid_argument("contact table entries must be finite");
    if (i > 0 && !(eta[i] > eta[i - 1]))
      throw std::invalid_argument("contact table eta must be strictly increasing");
    if (std::abs(angle[i]) >= 1.5)
      throw std::invalid_argument("contact angle must be below 1.5 rad");
  }
  return std::make_shared<Tabulated>(std::move(eta), std::move(radius_change), std::move(angle));
}

}  // namespace railquake
