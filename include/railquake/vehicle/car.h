// A railway car as data (model.md section 1): seven rigid bodies (car body and two truck
// frames with y, z, roll, pitch, yaw; four wheelsets with y, z, roll, yaw: 31 DOFs), the
// primary and secondary suspension as Connectors between attachment points, and one
// WheelRailContact per wheel (8); per truck, bump/rebound stroke stops beside each vertical
// air spring (named <truck>.air_spring_stop.<left|right>) and an anti-roll bar
// (<truck>.anti_roll_bar). A train is N such cars joined by couplers and inter-car
// yaw dampers.
//
// Vehicle frame: x in the running direction, y to the left, z up, origin at rail level under
// the car's centre. Positions of the bodies: trucks at x = +-L, wheelsets at +-L +- a; CG
// heights Hb (body), HT (truck), r0 (axle). Defaults: the Shinkansen-type intermediate car
// of shared/design/parameters.md; [P] paper, [S] public source, [D] derived, [E] estimate.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "railquake/contact/post_derailment.h"
#include "railquake/contact/wheel_rail_contact.h"
#include "railquake/integrators/static_equilibrium.h"
#include "railquake/system/assembler.h"
#include "railquake/system/system.h"
#include "railquake/track/rail_input.h"
#include "railquake/elements/body.h"
#include "railquake/vehicle/connector.h"
#include "railquake/elements/rigid_body.h"

namespace railquake {

struct VehicleParameters {
  // Masses [kg] and inertias [kg m^2]
  double body_mass = 32.0e3;                                  // [P]
  double body_roll_inertia = 7.0e4, body_pitch_inertia = 1.5e6, body_yaw_inertia = 1.5e6;  // [E]
  double truck_mass = 3.0e3;                                  // [P]
  double truck_roll_inertia = 2260, truck_pitch_inertia = 2710, truck_yaw_inertia = 3160;  // [S]
  double wheelset_mass = 2.0e3;                               // [P]
  double wheelset_roll_inertia = 1045, wheelset_yaw_inertia = 1045;  // [D]
  double wheelset_spin_inertia = 133;                         // [D]
  // Geometry [m]
  double car_length = 25.0;                                   // [P]
  double truck_half_distance = 8.75;                          // L [S]
  double half_wheelbase = 1.25;                               // a [S]
  double primary_half_span = 1.00;                            // b1 [S]
  double air_spring_half_span = 1.23;                         // b2 [S]
  double yaw_damper_half_span = 1.35;                         // b0 [S]
  double body_cg_height = 1.52;                               // Hb [S]
  double truck_cg_height = 0.51;                              // HT [S]
  double air_spring_height = 0.90;                            // [S]
  double lateral_damper_height = 0.80;                        // [E]
  double stopper_height = 0.80;                               // [E]
  double yaw_damper_height = 0.70;                            // [E]
  // Secondary suspension, per air spring (half side of one truck)
  double air_spring_vertical = 2.0e5, air_spring_lateral = 2.0e5, air_spring_longitudinal = 2.0e5;  // [P] N/m
  double air_spring_vertical_damping = 2.5e4;                 // [P] N s/m
  double lateral_damping = 2.0e4;                             // [P] one per truck, N s/m
  // Yaw damper (one per side per truck): bilinear force-velocity in series with a spring
  double yaw_damping_low = 2.45e6, yaw_damping_knee = 0.004, yaw_damping_high = 5.0e4;  // [S]
  double yaw_damper_series_stiffness = 8.8e6;                 // [S] N/m
  // Body-truck lateral stopper (one per truck): free gap, then a force table [P] gap, [S] table
  double stopper_gap = 0.020;
  std::vector<double> stopper_displacement{0.026, 0.032, 0.038, 0.044, 0.048};
  std::vector<double> stopper_force{2.0e3, 5.0e3, 11.0e3, 25.5e3, 49.0e3};
  // Air-spring stroke stops, per air spring, in parallel with its vertical spring (same
  // points, z): the bump stop (compression) and the rebound stop (extension), each a free
  // clearance then a force table against the stroke from the static, levelled height (the
  // levelling valve holds that height, so build_train measures the stroke from the static
  // elongation d_static = -(body_mass g / 4) / air_spring_vertical, not from the unloaded
  // spring). A one-point table is a second stiffness. air_spring_stops = false: none.
  //   bump [E]: a progressive rubber stop 40 mm below the static height, stiffening from
  //   0.5 to 2 MN/m over 20 mm (0.5 / 1 / 1.5 / 2 MN/m per 5 mm segment, 2 MN/m beyond).
  //   rebound [E]: 60 mm above it, a restraint cable/stop of 10 MN/m (50 kN at 65 mm).
  bool air_spring_stops = true;
  // Exact rotations of every body (Bryant angles, elements/body.h); false: the
  // small-rotation car, the finite one's limit at small amplitude (for comparisons).
  bool finite_rotations = true;
  double air_spring_bump_gap = 0.040;                         // [E] m
  std::vector<double> air_spring_bump_stroke{0.045, 0.050, 0.055, 0.060};    // [E] m
  std::vector<double> air_spring_bump_force{2.5e3, 7.5e3, 15.0e3, 25.0e3};   // [E] N
  double air_spring_rebound_gap = 0.060;                      // [E] m
  std::vector<double> air_spring_rebound_stroke{0.065};       // [E] m
  std::vector<double> air_spring_rebound_force{50.0e3};       // [E] N (10 MN/m)
  // Anti-roll bar, one per truck (vehicle/anti_roll_bar.h): M = k (roll_body - roll_truck)
  // + c (rates). [E] 2.0 MN m/rad: the middle of the 1-3 MN m/rad per truck of published
  // high-speed sets; no damping. Both 0: no bar.
  double anti_roll_bar_stiffness = 2.0e6;                     // [E] N m/rad per truck
  double anti_roll_bar_damping = 0.0;                         // [E] N m s/rad per truck
  // The static elongation of one air spring, d = (u_body - u_truck).z < 0, from which the
  // stroke stops measure: -(body_mass g / 4) / air_spring_vertical (-0.392 m by default).
  double air_spring_static_elongation(double g = kStandardGravity) const {
    return -(body_mass * g / 4.0) / air_spring_vertical;
  }
  // Primary suspension, per axle box (half side of one wheelset)
  double axle_spring_vertical = 1.2e6;                        // [P] N/m
  double axle_damping_vertical = 4.0e4;                       // [P] N s/m
  double axle_box_longitudinal = 14.7e6, axle_box_lateral = 6.5e6;  // [S] N/m
  // Couplers between cars, at the car ends [E]
  double coupler_height = 1.0;
  double coupler_lateral = 5.0e5, coupler_vertical = 5.0e5;   // N/m
  double intercar_yaw_damping = 2.0e5, intercar_damper_half_span = 1.2;  // N s/m, m
  // Wheel/rail contact (r0 and b there)
  WheelRailParameters contact;

  double total_mass() const { return body_mass + 2 * truck_mass + 4 * wheelset_mass; }
  // Static wheel load on level track: total weight / 8 (56.4 kN for the default car).
  double static_wheel_load(double g = kStandardGravity) const { return total_mass() * g / 8.0; }
  bool IsValid(std::string* error) const;
};

// The fastest train a model takes, 1000 km/h: above every wheel-rail vehicle (the record
// is 575 km/h). A speed past it is an input error, not a case to run.
inline constexpr double kMaxTrainSpeedKmh = 1000.0;
inline constexpr double kMaxTrainSpeed = kMaxTrainSpeedKmh / 3.6;  // m/s

struct TrainSpec {
  int cars = 1;               // 1..16
  double speed = 0.0;         // [m/s], >= 0
  int heading = 1;            // +1: runs in +x; -1: reverse
  double x_front = 0.0;       // line position of the first car's centre at t = t0
  double t0 = 0.0;            // [s]
  bool IsValid(std::string* error) const;
};

// What was built, for outputs, criteria and initial guesses.
struct CarHandles {
  BodyDofs body;
  std::array<BodyDofs, 2> trucks;
  std::array<BodyDofs, 4> wheelsets;               // front to rear
  std::array<const WheelRailContact*, 8> wheels{};  // ws0 left, ws0 right, ws1 left, ...
  std::array<const PostDerailmentContact*, 8> post{};  // the same order; null without
  std::string name;
};

struct TrainHandles {
  std::vector<CarHandles> cars;
};

// Adds the train to the system (bodies, suspension, contacts on `rails`, couplers).
// std::invalid_argument on invalid parameters.
TrainHandles build_train(System& system, const VehicleParameters& vehicle, const TrainSpec& train,
                         std::shared_ptr<const RailInput> rails);

// What the wheels run on: the prescribed part (irregularity, shaking; required) plus either
// the rail beams of a RailTrack or rails that follow the deck (DeckRails), or neither; and
// optionally the post-derailment model: each wheel then gets a PostDerailmentContact
// (inactive) and its WheelRailContact's switch (WheelRailContact::DerailSwitch) activates it.
struct TrainRails {
  std::shared_ptr<const RailInput> prescribed;
  const RailTrack* track = nullptr;
  const DeckRails* deck = nullptr;
  const PostDerailmentParameters* post_derailment = nullptr;
};
// std::invalid_argument also when both track and deck are given or prescribed is null.
TrainHandles build_train(System& system, const VehicleParameters& vehicle, const TrainSpec& train,
                         const TrainRails& rails);

// A starting guess for the static solve (KINSOL from zero fails: the Hertz springs have
// no stiffness at zero compression): each wheel at its static Hertz compression, the
// suspension deflected by the static load path. Writes displacements into y.
void static_initial_guess(const Assembler& assembler, const VehicleParameters& vehicle,
                          const TrainHandles& train, std::span<double> y);

// Static options for a train: the defaults with jacobian_shift = 1 N/m (a car at rest has
// no lateral creep stiffness, so its lateral position is undetermined: see StaticOptions).
StaticOptions train_static_options();

// The train's static equilibrium: static_initial_guess, then KINSOL with `options` as given.
RunSummary solve_train_static(Assembler& assembler, const VehicleParameters& vehicle,
                              const TrainHandles& train, std::span<double> y, std::span<double> yp,
                              const StaticOptions& options = train_static_options());

}  // namespace railquake
