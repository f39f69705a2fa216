// Rigid-body kinematics for the vehicle (model.md section 1): a body carries a chosen subset
// of the six DOFs of its centre of gravity: the CG's displacement (x, y, z) and Bryant
// angles (roll phi about x, then pitch theta about the once-rotated y, then yaw psi about the
// twice-rotated z; the sequence multibody codes use for vehicles), so that the body's
// orientation is
//   R = Rx(phi) Ry(theta) Rz(psi)        (body frame -> line frame)
// and a point at offset r from the CG (given in the reference, unrotated position) moves by
//   u = u_cg + (R - I) r                                            (finite rotations)
// Its angular velocity is  omega = phi' e_x + theta' Rx e_y + psi' Rx Ry e_z  (line frame),
//   omega_body = R^T omega = (c_th c_ps phi' + s_ps th', -c_th s_ps phi' + c_ps th',
//                             s_th phi' + psi').
// Absent angles are held at zero. Rotations are exact: a body that leans carries its lever
// arms with it (the overturning moment of a leaning car's weight, P-delta), and a car that
// rolls over is seen to roll over.
//
// The small-rotation kinematics u = u_cg + theta x r, theta = (roll, pitch, yaw), are the
// first-order term of R r - r and stay available (RotationKinematics::small) as the limit
// that the finite model must reproduce at small amplitude (tests) and for comparisons.
// There the displacement of a point along a unit direction e is linear in the DOFs,
//   u . e = e . u_cg + theta . (r x e),
// the "kinematic row" (kinematic_row below) that is also the finite rotations' row at zero
// angles.
// Axes: x along the line, y lateral, z up (model.md). Positive pitch turns +x towards -z
// (nose down), positive yaw turns +x towards +y, positive roll turns +y towards +z: each a
// right-handed rotation about its axis.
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

// How a body's attachment points follow its rotations.
enum class RotationKinematics { finite, small };

// The body's rotation matrix and its first and second derivatives in the angles, at the
// angles last asked for (elements/body.cpp), shared by every attachment point of one body so
// that the trigonometry and the products of the elementary rotations are done once per body
// and state, not once per connector end. Not for sharing between threads: each thread builds
// its own system.
struct RotationCache;

struct BodyDofs {
  // System DOF of each axis, -1 where the body lacks it (that motion is held at zero).
  std::array<DofId, kBodyAxes> dof{-1, -1, -1, -1, -1, -1};
  RotationKinematics rotations = RotationKinematics::finite;
  std::shared_ptr<RotationCache> rotation_cache;  // set by add_body_dofs; may be null

  bool has(int axis) const { return dof[static_cast<std::size_t>(axis)] >= 0; }
  int count() const {
    int n = 0;
    for (DofId d : dof) n += d >= 0 ? 1 : 0;
    return n;
  }
  bool is_ground() const { return count() == 0; }
};

// Adds the DOFs "<name>.<axis>" for the axes listed in `mask` (tokens x, y, z, roll, pitch,
// yaw separated by spaces or commas, e.g. "y z roll pitch yaw"), in BodyAxis order whatever
// the mask order, with zero initial displacement and velocity. std::invalid_argument on an
// empty name, an empty mask, an unknown or repeated token (and on DOF names already taken,
// from System::add_dof).
BodyDofs add_body_dofs(System& system, const std::string& name, std::string_view mask,
                       RotationKinematics rotations = RotationKinematics::finite);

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

// The kinematic row of point p along unit direction e at zero angles (for small rotations:
// at every state): pairs (DOF, coefficient) with
// u . e = sum coefficient * q (prescribed ground motion excluded). Coefficients e_i for the
// translations and (r x e)_i for the rotations; absent DOFs and exact zeros are dropped, in
// BodyAxis order.
std::vector<std::pair<DofId, double>> kinematic_row(const BodyPoint& p, const Eigen::Vector3d& e);

// R = Rx(roll) Ry(pitch) Rz(yaw).
Eigen::Matrix3d bryant_rotation(double roll, double pitch, double yaw);

// The displacement of point p for the body coordinates `axis_values` (x, y, z, roll, pitch,
// yaw; entries of absent DOFs are ignored and taken as zero): u_cg + (R - I) r for finite
// rotations, u_cg + theta x r for small ones, plus the prescribed ground displacement at t
// for a ground point.
Eigen::Vector3d point_displacement(const BodyPoint& p, const std::array<double, kBodyAxes>& axis_values,
                                   double t = 0.0);

// The point's displacement with its first and second derivatives in the body's axes:
//   jacobian.col(a)        = du/dq_a          (a in BodyAxis order; zero for absent axes)
//   hessian[3 (a-3) + (b-3)] = d2u/dq_a dq_b   (rotations a, b; zero for small rotations)
// (translations enter linearly). Ground motion is not included.
struct PointKinematics {
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 3, kBodyAxes> jacobian = Eigen::Matrix<double, 3, kBodyAxes>::Zero();
  std::array<Eigen::Vector3d, 9> hessian;  // set by point_kinematics with with_hessian only
};
// with_hessian = false leaves the Hessian unset (the residual needs none).
PointKinematics point_kinematics(const BodyPoint& p, const std::array<double, kBodyAxes>& axis_values,
                                 bool with_hessian = true);

// What a connector along the unit vector e reads of point_kinematics: d = e . u,
// g[a] = e . du/dq_a and h[3 (a-3) + (b-3)] = e . d2u/dq_a dq_b (with_hessian only), without
// filling the 3 x 6 Jacobian and the nine Hessian vectors: a connector's two ends are
// evaluated at every connector in every residual (benchmarks/README.md, "Speed toward the
// limit"). For finite rotations each is e . (M r) with one of the body's cached matrices R,
// dR/da, d2R/da db (made once per body and state). Entries of absent axes are 0.
struct PointProjection {
  double d = 0.0;
  std::array<double, kBodyAxes> g;
  std::array<double, 9> h;
};
void project_point_kinematics(const BodyPoint& p, const std::array<double, kBodyAxes>& axis_values,
                              const Eigen::Vector3d& e, bool with_hessian, PointProjection& out);

// omega_body = K(angles) angles' for R = Rx Ry Rz (header): the columns of K belong to roll,
// pitch, yaw. And the line-frame matrix K_line = R K (omega = K_line angles').
Eigen::Matrix3d bryant_body_rate_matrix(double roll, double pitch, double yaw);

}  // namespace railquake
