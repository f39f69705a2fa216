#include "railquake/vehicle/body.h"

#include <algorithm>
#include <stdexcept>

#include <Eigen/Geometry>  // cross(): declared in Core, defined here

namespace railquake {
namespace {

constexpr std::array<std::string_view, kBodyAxes> kAxisNames = {"x", "y", "z", "roll", "pitch", "yaw"};

}  // namespace

std::string_view body_axis_name(int axis) {
  if (axis < 0 || axis >= kBodyAxes) throw std::out_of_range("body axis index out of range");
  return kAxisNames[static_cast<std::size_t>(axis)];
}

int BodyDofs::count() const {
  return static_cast<int>(std::count_if(dof.begin(), dof.end(), [](DofId d) { return d >= 0; }));
}

BodyDofs add_body_dofs(System& system, const std::string& name, std::string_view mask) {
  if (name.empty()) throw std::invalid_argument("add_body_dofs: a body needs a name");
  std::array<bool, kBodyAxes> wanted{};
  bool any = false;
  std::size_t i = 0;
  while (i < mask.size()) {
    if (mask[i] == ' ' || mask[i] == ',' || mask[i] == '\t') { ++i; continue; }
    std::size_t j = i;
    while (j < mask.size() && mask[j] != ' ' && mask[j] != ',' && mask[j] != '\t') ++j;
    const std::string_view token = mask.substr(i, j - i);
    const auto it = std::find(kAxisNames.begin(), kAxisNames.end(), token);
    if (it == kAxisNames.end())
      throw std::invalid_argument("body '" + name + "': unknown DOF '" + std::string(token) +
                                  "' in mask '" + std::string(mask) +
                                  "' (allowed: x, y, z, roll, pitch, yaw)");
    const auto axis = static_cast<std::size_t>(it - kAxisNames.begin());
    if (wanted[axis])
      throw std::invalid_argument("body '" + name + "': DOF '" + std::string(token) +
                                  "' appears twice in mask '" + std::string(mask) + "'");
    wanted[axis] = true;
    any = true;
    i = j;
  }
  if (!any)
    throw std::invalid_argument("body '" + name + "': empty DOF mask (list some of x, y, z, roll, pitch, yaw)");
  BodyDofs b;
  for (std::size_t a = 0; a < kBodyAxes; ++a)
    if (wanted[a]) b.dof[a] = system.add_dof(name + "." + std::string(kAxisNames[a]));
  return b;
}

bool BodyPoint::has_ground_motion() const {
  return std::any_of(ground_motion.begin(), ground_motion.end(), [](const auto& f) { return f != nullptr; });
}

Eigen::Vector3d BodyPoint::ground_displacement(double t) const {
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i)
    if (ground_motion[static_cast<std::size_t>(i)]) u[i] = ground_motion[static_cast<std::size_t>(i)]->value(t);
  return u;
}

Eigen::Vector3d BodyPoint::ground_velocity(double t) const {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i)
    if (ground_motion[static_cast<std::size_t>(i)]) v[i] = ground_motion[static_cast<std::size_t>(i)]->rate(t);
  return v;
}

std::vector<std::pair<DofId, double>> kinematic_row(const BodyPoint& p, const Eigen::Vector3d& e) {
  // u . e = e . u_cg + (theta x r) . e = e . u_cg + theta . (r x e)
  const Eigen::Vector3d r_cross_e = p.offset.cross(e);
  const std::array<double, kBodyAxes> coefficient = {e.x(), e.y(), e.z(),
                                                      r_cross_e.x(), r_cross_e.y(), r_cross_e.z()};
  std::vector<std::pair<DofId, double>> row;
  for (std::size_t a = 0; a < kBodyAxes; ++a)
    if (p.body.dof[a] >= 0 && coefficient[a] != 0.0) row.emplace_back(p.body.dof[a], coefficient[a]);
  return row;
}

Eigen::Vector3d point_displacement(const BodyPoint& p, const std::array<double, kBodyAxes>& axis_values,
                                   double t) {
  Eigen::Vector3d u_cg = Eigen::Vector3d::Zero(), theta = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    if (p.body.has(i)) u_cg[i] = axis_values[static_cast<std::size_t>(i)];
    if (p.body.has(i + 3)) theta[i] = axis_values[static_cast<std::size_t>(i + 3)];
  }
  return u_cg + theta.cross(p.offset) + p.ground_displacement(t);
}

}  // namespace railquake
