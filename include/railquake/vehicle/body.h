// Rigid-body kinematics for the vehicle (model.md section 1): a body carries a chosen subset
// of the six small-rotation DOFs of its centre of gravity, and a point at offset r from the
// CG moves by
//   u = u_cg + theta x r,   theta = (roll, pitch, yaw) about (x, y, z),
// the first-order (small-rotation) term of the rotation R(theta) r - r. So the displacement
// of a point along a unit direction e is linear in the body's DOFs,
//   u . e = e . u_cg + theta . (r x e)          (scalar triple product),
// one "kinematic row" that every connector uses both for its relative displacement and,
// transposed, for the generalised forces of its end loads (virtual work).
// Axes: x along the line, y lateral, z up (model.md). Positive pitch turns +x towards -z
// (nose down), positive yaw turns +x towards +y, positive roll turns +y towards +z.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "railquake/seismic/time_function.h"
#include "railquake/system/system.h"

namespace railquake {

// Position of each DOF in BodyDofs::dof: translations x, y, z, then rotations about them.
enum BodyAxis : int { body_x = 0, body_y, body_z, body_roll, body_pitch, body_yaw };
inline constexpr int kBodyAxes = 6;
// Mask tokens, in BodyAxis order ("x" ... "yaw").
std::string_view body_axis_name(int axis);

struct BodyDofs {
  // System DOF of each axis, -1 where the body lacks it (that motion is held at zero).
  std::array<DofId, kBodyAxes> dof{-1, -1, -1, -1, -1, -1};

  bool has(int axis) const { return dof[static_cast<std::size_t>(axis)] >= 0; }
  int count() const;
  bool is_ground() const { return count() == 0; }
};

// Adds the DOFs "<name>.<axis>" for the axes listed in `mask` (tokens x, y, z, roll, pitch,
// yaw separated by spaces or commas, e.g. "y z roll pitch yaw"), in BodyAxis order whatever
// the mask order, with zero initial displacement and velocity. std::invalid_argument on an
// empty name, an empty mask, an unknown or repeated token (and on DOF names already taken,
// from System::add_dof).
BodyDofs add_body_dofs(System& system, const std::string& name, std::string_view mask);

// An attachment point: at `offset` r from the CG of `body`, or, when the body has no DOF, a
// point of the ground that is fixed or moves with a prescribed displacement (x, y, z time
// functions; null = that component fixed), e.g. the earthquake under a support.
struct BodyPoint {
  BodyDofs body;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::array<std::shared_ptr<const TimeFunction>, 3> ground_motion{};

  static BodyPoint on(const BodyDofs& body, const Eigen::Vector3d& offset) {
    return BodyPoint{body, offset, {}};
  }
  static BodyPoint fixed() { return BodyPoint{}; }
  static BodyPoint moving(std::array<std::shared_ptr<const TimeFunction>, 3> motion) {
    return BodyPoint{BodyDofs{}, Eigen::Vector3d::Zero(), std::move(motion)};
  }
  bool is_ground() const { return body.is_ground(); }
  bool has_ground_motion() const;
  // Prescribed displacement and velocity of a ground point (zero for a body point).
  Eigen::Vector3d ground_displacement(double t) const;
  Eigen::Vector3d ground_velocity(double t) const;
};

// The kinematic row of point p along unit direction e: pairs (DOF, coefficient) with
// u . e = sum coefficient * q (prescribed ground motion excluded). Coefficients e_i for the
// translations and (r x e)_i for the rotations; absent DOFs and exact zeros are dropped, in
// BodyAxis order.
std::vector<std::pair<DofId, double>> kinematic_row(const BodyPoint& p, const Eigen::Vector3d& e);

// u = u_cg + theta x r of point p for the body coordinates `axis_values` (x, y, z, roll,
// pitch, yaw; entries of absent DOFs are ignored and taken as zero), plus the prescribed
// ground displacement at t for a ground point.
Eigen::Vector3d point_displacement(const BodyPoint& p, const std::array<double, kBodyAxes>& axis_values,
                                   double t = 0.0);

}  // namespace railquake
