#include "railquake/elements/body.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>  // cross(): declared in Core, defined here

namespace railquake {
namespace {

constexpr std::array<std::string_view, kBodyAxes> kAxisNames = {"x", "y", "z", "roll", "pitch", "yaw"};

std::shared_ptr<RotationCache> make_rotation_cache();

}  // namespace

std::string_view body_axis_name(int axis) {
  if (axis < 0 || axis >= kBodyAxes) throw std::out_of_range("body axis index out of range");
  return kAxisNames[static_cast<std::size_t>(axis)];
}

BodyDofs add_body_dofs(System& system, const std::string& name, std::string_view mask,
                       RotationKinematics rotations) {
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
  b.rotations = rotations;
  b.rotation_cache = make_rotation_cache();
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

namespace {

// The elementary rotations and their first two derivatives in their angle.
struct Elementary {
  Eigen::Matrix3d R, dR, ddR;
};

Elementary rot_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Elementary e;
  e.R << 1, 0, 0, 0, c, -s, 0, s, c;
  e.dR << 0, 0, 0, 0, -s, -c, 0, c, -s;
  e.ddR << 0, 0, 0, 0, -c, s, 0, -s, -c;
  return e;
}
Elementary rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Elementary e;
  e.R << c, 0, s, 0, 1, 0, -s, 0, c;
  e.dR << -s, 0, c, 0, 0, 0, -c, 0, -s;
  e.ddR << -c, 0, -s, 0, 0, 0, s, 0, -c;
  return e;
}
Elementary rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Elementary e;
  e.R << c, -s, 0, s, c, 0, 0, 0, 1;
  e.dR << -s, -c, 0, c, -s, 0, 0, 0, 0;
  e.ddR << -c, s, 0, -s, -c, 0, 0, 0, 0;
  return e;
}

}  // namespace

// One body's orientation at the angles last asked for: the rotation R = Rx Ry Rz, its three
// first derivatives dR/da (a = roll, pitch, yaw) and, made only when a Jacobian asks, its
// six distinct second derivatives d2R/da db. Made once per body and state, then every
// attachment point of the body costs one 3x3 product per matrix instead of the nested
// elementary products.
struct RotationCache {
  bool valid = false, second_valid = false;
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  Elementary X, Y, Z;
  Eigen::Matrix3d R, dR[3];
  Eigen::Matrix3d ddR[3][3];  // symmetric in (a, b): both halves filled
};

namespace {

std::shared_ptr<RotationCache> make_rotation_cache() { return std::make_shared<RotationCache>(); }

// The body's rotation matrices at (roll, pitch, yaw): the body's cache, refreshed when it
// holds other angles, or `own` when the body has no cache; the second derivatives as well
// with `second`. Read in place (no copy: a point's kinematics runs at every connector end in
// every residual).
const RotationCache& rotation_matrices(const BodyDofs& body, double roll, double pitch, double yaw, bool second,
                                       RotationCache& own) {
  RotationCache* c = body.rotation_cache ? body.rotation_cache.get() : &own;
  if (!(c->valid && c->roll == roll && c->pitch == pitch && c->yaw == yaw)) {
    c->X = rot_x(roll);
    c->Y = rot_y(pitch);
    c->Z = rot_z(yaw);
    const Eigen::Matrix3d YZ = c->Y.R * c->Z.R;
    c->R.noalias() = c->X.R * YZ;
    c->dR[0].noalias() = c->X.dR * YZ;
    c->dR[1].noalias() = c->X.R * (c->Y.dR * c->Z.R);
    c->dR[2].noalias() = c->X.R * (c->Y.R * c->Z.dR);
    c->valid = true;
    c->second_valid = false;
    c->roll = roll;
    c->pitch = pitch;
    c->yaw = yaw;
  }
  if (second && !c->second_valid) {
    const Elementary &X = c->X, &Y = c->Y, &Z = c->Z;
    c->ddR[0][0].noalias() = X.ddR * (Y.R * Z.R);
    c->ddR[0][1].noalias() = X.dR * (Y.dR * Z.R);
    c->ddR[0][2].noalias() = X.dR * (Y.R * Z.dR);
    c->ddR[1][1].noalias() = X.R * (Y.ddR * Z.R);
    c->ddR[1][2].noalias() = X.R * (Y.dR * Z.dR);
    c->ddR[2][2].noalias() = X.R * (Y.R * Z.ddR);
    c->ddR[1][0] = c->ddR[0][1];
    c->ddR[2][0] = c->ddR[0][2];
    c->ddR[2][1] = c->ddR[1][2];
    c->second_valid = true;
  }
  return *c;
}

std::array<double, kBodyAxes> present_values(const BodyDofs& b, const std::array<double, kBodyAxes>& v) {
  std::array<double, kBodyAxes> out{};
  for (std::size_t a = 0; a < kBodyAxes; ++a) out[a] = b.dof[a] >= 0 ? v[a] : 0.0;
  return out;
}

}  // namespace

Eigen::Matrix3d bryant_rotation(double roll, double pitch, double yaw) {
  return rot_x(roll).R * rot_y(pitch).R * rot_z(yaw).R;
}

Eigen::Matrix3d bryant_body_rate_matrix(double /*roll*/, double pitch, double yaw) {
  const double ct = std::cos(pitch), st = std::sin(pitch), cp = std::cos(yaw), sp = std::sin(yaw);
  Eigen::Matrix3d K;
  K << ct * cp, sp, 0.0,  //
      -ct * sp, cp, 0.0,  //
      st, 0.0, 1.0;
  return K;
}

PointKinematics point_kinematics(const BodyPoint& p, const std::array<double, kBodyAxes>& axis_values,
                                 bool with_hessian) {
  PointKinematics k;
  const bool finite = p.body.rotations == RotationKinematics::finite && !p.is_ground();
  // Eigen's vectors start uninitialised; the finite path below writes all nine.
  if (with_hessian && !finite)
    for (Eigen::Vector3d& h : k.hessian) h.setZero();
  if (p.is_ground()) return k;
  const std::array<double, kBodyAxes> q = present_values(p.body, axis_values);
  const Eigen::Vector3d& r = p.offset;
  for (int i = 0; i < 3; ++i)
    if (p.body.has(i)) {
      k.displacement[i] = q[static_cast<std::size_t>(i)];
      k.jacobian(i, i) = 1.0;
    }
  if (p.body.rotations == RotationKinematics::small) {
    const Eigen::Vector3d theta(q[3], q[4], q[5]);
    k.displacement += theta.cross(r);
    for (int a = 0; a < 3; ++a)
      if (p.body.has(3 + a)) k.jacobian.col(3 + a) = Eigen::Vector3d::Unit(a).cross(r);
    return k;
  }
  RotationCache own;
  const RotationCache& c = rotation_matrices(p.body, q[3], q[4], q[5], with_hessian, own);
  k.displacement += c.R * r - r;
  const bool has[3] = {p.body.has(body_roll), p.body.has(body_pitch), p.body.has(body_yaw)};
  for (int a = 0; a < 3; ++a)
    if (has[a]) k.jacobian.col(3 + a) = c.dR[a] * r;
  if (!with_hessian) return k;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      k.hessian[static_cast<std::size_t>(3 * a + b)] =
          (has[a] && has[b]) ? Eigen::Vector3d(c.ddR[a][b] * r) : Eigen::Vector3d::Zero();
  return k;
}

void project_point_kinematics(const BodyPoint& p, const std::array<double, kBodyAxes>& axis_values,
                              const Eigen::Vector3d& e, bool with_hessian, PointProjection& out) {
  if (p.body.rotations != RotationKinematics::finite || p.is_ground()) {
    const PointKinematics k = point_kinematics(p, axis_values, with_hessian);
    out.d = e.dot(k.displacement);
    for (int a = 0; a < kBodyAxes; ++a) out.g[static_cast<std::size_t>(a)] = e.dot(k.jacobian.col(a));
    if (with_hessian)
      for (std::size_t h = 0; h < 9; ++h) out.h[h] = e.dot(k.hessian[h]);
    return;
  }
  // The finite path of point_kinematics, projected: e . (M r) for each of the body's
  // matrices, and e . u_cg for the translations.
  const std::array<double, kBodyAxes> q = present_values(p.body, axis_values);
  const Eigen::Vector3d& r = p.offset;
  double d = 0.0;
  for (int i = 0; i < 3; ++i) {
    const bool has = p.body.has(i);
    if (has) d += e[i] * q[static_cast<std::size_t>(i)];
    out.g[static_cast<std::size_t>(i)] = has ? e[i] : 0.0;
  }
  RotationCache own;
  const RotationCache& c = rotation_matrices(p.body, q[3], q[4], q[5], with_hessian, own);
  out.d = d + (e.dot(c.R * r) - e.dot(r));
  const bool has[3] = {p.body.has(body_roll), p.body.has(body_pitch), p.body.has(body_yaw)};
  for (int a = 0; a < 3; ++a) out.g[static_cast<std::size_t>(3 + a)] = has[a] ? e.dot(c.dR[a] * r) : 0.0;
  if (!with_hessian) return;
  for (int a = 0; a < 3; ++a)
    for (int b = a; b < 3; ++b) {
      const double h = (has[a] && has[b]) ? e.dot(c.ddR[a][b] * r) : 0.0;
      out.h[static_cast<std::size_t>(3 * a + b)] = h;
      out.h[static_cast<std::size_t>(3 * b + a)] = h;
    }
}

Eigen::Vector3d point_displacement(const BodyPoint& p, const std::array<double, kBodyAxes>& axis_values,
                                   double t) {
  return point_kinematics(p, axis_values, false).displacement + p.ground_displacement(t);
}

}  // namespace railquake
