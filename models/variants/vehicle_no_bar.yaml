# Variant of models/vehicle_shinkansen.yaml for the shake-table attribution study
# (studies/shake_table_variants/): the same car but for the line marked 'variant'.
# Shinkansen-type intermediate car, empty: every field of VehicleParameters (and of its
# WheelRailParameters under `contact:`) with the railquake defaults, so that this file
# reads back as exactly VehicleParameters{} (tests/train_model_test.cpp checks it).
# Schema: include/railquake/io/vehicle_file.h, models/README.md ("Vehicle file").
#
# Source tags, as in shared/design/parameters.md:
#   [P] the RTRI paper (Sogabe et al.)     [S] a public source (named there)
#   [D] derived by computation from a public source
#   [E] ESTIMATE: an engineering estimate with no source; kept here, marked, and exposed to
#       sensitivity studies.
# Where parameters.md has no row for a field, the tag is the one in
# include/railquake/vehicle/car.h / contact/wheel_rail_contact.h (said so as "car.h").
# SI units (m, kg, s, N, rad) except flange_angle_deg and tread angle_deg (degrees).
name: shinkansen intermediate car
description: defaults of shared/design/parameters.md (empty car, 25 m, 31 DOF)

# --- masses [kg] and inertias [kg m^2] ---
body_mass: 32.0e3                 # [P] 32.0 t
body_roll_inertia: 7.0e4          # [E] estimate: scaled from CRH380A / Manchester benchmark sets
body_pitch_inertia: 1.5e6         # [E] estimate: as above
body_yaw_inertia: 1.5e6           # [E] estimate: as above
truck_mass: 3.0e3                 # [P] 3.0 t
truck_roll_inertia: 2260          # [S] a published high-speed set with a 3.0 t frame
truck_pitch_inertia: 2710         # [S] as above
truck_yaw_inertia: 3160           # [S] as above
wheelset_mass: 2.0e3              # [P] 2.0 t
wheelset_roll_inertia: 1045       # [D] scaled by mass from a CRH380A set
wheelset_yaw_inertia: 1045        # [D] as above
wheelset_spin_inertia: 133        # [D] as above

# --- geometry [m] (heights above rail level) ---
car_length: 25.0                  # [P]
truck_half_distance: 8.75         # [S] L: truck centre distance 2L = 17.5 m
half_wheelbase: 1.25              # [S] a: wheelbase 2a = 2.5 m
primary_half_span: 1.00           # [S] b1
air_spring_half_span: 1.23        # [S] b2
yaw_damper_half_span: 1.35        # [S] b0 (CRH380A set)
body_cg_height: 1.52              # [S] Hb
truck_cg_height: 0.51             # [S] HT
air_spring_height: 0.90           # [S] air spring centre
lateral_damper_height: 0.80       # [E] estimate (car.h; no row in parameters.md)
stopper_height: 0.80              # [E] estimate (car.h; no row in parameters.md)
yaw_damper_height: 0.70           # [E] estimate (car.h; no row in parameters.md)

# --- secondary suspension, per air spring (half side of one truck) ---
air_spring_vertical: 2.0e5        # [P] 200 kN/m
air_spring_lateral: 2.0e5         # [P] 200 kN/m (horizontal)
air_spring_longitudinal: 2.0e5    # [P] 200 kN/m (horizontal)
air_spring_vertical_damping: 2.5e4  # [P] 25 kN s/m
lateral_damping: 2.0e4            # [P] 20 kN s/m, one lateral damper per truck

# --- yaw damper (one per side per truck): bilinear force-velocity law in series with a spring ---
yaw_damping_low: 2.45e6           # [S] CRH380A set: 2.45 MN s/m up to the knee
yaw_damping_knee: 0.004           # [S] CRH380A set: knee at 0.004 m/s
yaw_damping_high: 5.0e4           # [S] CRH380A set: 50 kN s/m beyond the knee
yaw_damper_series_stiffness: 8.8e6  # [S] CRH380A set: 8.8 MN/m

# --- body-truck lateral stopper (one per truck): free gap, then a force table ---
stopper_gap: 0.020                # [P] free gap 20 mm (the paper varies 20-30 mm)
stopper_displacement: [0.026, 0.032, 0.038, 0.044, 0.048]  # [S] force table, displacement [m]
stopper_force: [2.0e3, 5.0e3, 11.0e3, 25.5e3, 49.0e3]      # [S] force table, force [N]

# --- air-spring stroke stops, per air spring, beside its vertical spring (no row in parameters.md) ---
# Strokes are measured from the static, levelled height (the levelling valve holds it), i.e.
# from the static elongation -(body_mass g / 4) / air_spring_vertical = -0.392 m, not from the
# unloaded spring. Each table: force [N] against |stroke| [m], zero at the gap, last slope
# beyond; one point = a second stiffness. air_spring_stops: false removes them.
air_spring_stops: true
# Exact (Bryant-angle) rotations of every body; false gives the small-rotation car, the
# finite one's limit at small amplitude, for comparisons only.
finite_rotations: true
air_spring_bump_gap: 0.040        # [E] estimate: bump (compression) clearance 40 mm, of the order of a Shinkansen-type air spring's emergency-stop clearance
air_spring_bump_stroke: [0.045, 0.050, 0.055, 0.060]  # [E] estimate: progressive rubber bump stop, stroke [m] ...
air_spring_bump_force: [2.5e3, 7.5e3, 15.0e3, 25.0e3] # [E] ... force [N]: 0.5 / 1 / 1.5 / 2 MN/m per 5 mm, 2 MN/m beyond
air_spring_rebound_gap: 0.060     # [E] estimate: rebound (extension) clearance 60 mm to the restraint
air_spring_rebound_stroke: [0.065]  # [E] estimate: restraint cable/stop, a second stiffness ...
air_spring_rebound_force: [50.0e3]  # [E] ... of 10 MN/m (50 kN 5 mm past the gap): a stiff limit

# --- anti-roll bar, one per truck (no row in parameters.md) ---
anti_roll_bar_stiffness: 0.0   # variant: no anti-roll bar
anti_roll_bar_damping: 0.0        # [E] estimate: none [N m s/rad]

# --- primary suspension, per axle box (half side of one wheelset) ---
axle_spring_vertical: 1.2e6       # [P] 1200 kN/m
axle_damping_vertical: 4.0e4      # [P] 40 kN s/m
axle_box_longitudinal: 14.7e6     # [S] CRH380A set: 14.7 MN/m per box
axle_box_lateral: 6.5e6           # [S] CRH380A set: 6.5 MN/m per box

# --- couplers between cars, at the car ends (no row in parameters.md) ---
coupler_height: 1.0               # [E] estimate (car.h)
coupler_lateral: 5.0e5            # [E] estimate (car.h) N/m
coupler_vertical: 5.0e5           # [E] estimate (car.h) N/m
intercar_yaw_damping: 2.0e5       # [E] estimate (car.h) N s/m
intercar_damper_half_span: 1.2    # [E] estimate (car.h) m

# --- wheel/rail contact, per wheel ---
contact:
  nominal_radius: 0.43            # [S] wheel radius r0
  contact_half_distance: 0.745    # [S] contact-point half-distance b
  hertz_G: 4.42e-8                # [D] exact elliptical Hertz, r 0.43 m on a 600 mm rail crown: d = G P^(2/3)
  reference_load: 56.4e3          # [D] the static wheel load (32 + 2x3 + 4x2) t x g / 8, at which f11..f23 hold
  f11: 10.7e6                     # [D] Kalker's tables at 56.4 kN [N]
  f22: 9.0e6                      # [D] Kalker's tables at 56.4 kN [N]
  f23: 19.1e3                     # [D] Kalker's tables at 56.4 kN [N m]
  friction: 0.3                   # [E] estimate
  creep_speed_floor: 1.0          # [E] estimate (wheel_rail_contact.h): numerical regularisation at standstill [m/s]
  flange_clearance: 0.006         # [E] estimate (wheel_rail_contact.h): lateral play to flange contact [m]
  flange_angle_deg: 65            # [E] estimate: 65 deg
  flange_height: 0.030            # [P] 30 mm
  rail_lateral_stiffness: 3.0e7   # [E] estimate: k_p about 30 MN/m per fastener (5e7 N/m per m of rail)
  flange_slip_speed: 0.01         # [E] estimate: tanh regularisation of the flange-face friction [m/s]
  flange_tip_rounding: 0.002      # [E] estimate: the flange tip's rounding, the blend width between the flange face and the tip on the crown [m]
  rail_head_width: 0.065          # [S] JIS E 1101 60 kg rail head width: the flange tip rides on the crown up to its field edge [m]
  flange_creep_fade: 0.0005       # [E] numerical smoothing: the tread's lateral creep is withdrawn over the first 0.5 mm of flange overlap [m]
  max_compression: 0.005          # numerical guard, not a physical parameter (wheel_rail_contact.h): beyond it a step is refused as non-physical [m]
  tread:
    conical: 0.025                # [S] conical tread, gradient 1/40 (an arc tread acts like about 1/16)
