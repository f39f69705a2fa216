# railquake verification model: the default model shipped with railquake.
#
# Two independent parts in one system, each with something to check it against:
#  1. a wheelset-like sprung mass crossing a simply supported rail at 75 m/s (vehicle-bridge
#     interaction: moving_spring on a beam_line; light-rider limit = Fryba's moving force);
#  2. a mass dropping onto a stopper (gap_spring): contact lasts about pi sqrt(m/k) and the
#     mass rebounds with the impact speed (no damping).
# Units SI. Tags as in shared/design/parameters.md: [P] RTRI paper (Sogabe et al.),
# [S] public source, [D] derived by computation, [E] engineering estimate (no source).
#
# Part 1 is a beam test, not a realistic track: a bare rail over 20 m with no fasteners is
# very flexible (static midspan deflection under the wheel, P L^3 / 48 EI, is about 0.51 m;
# first bending frequency (pi / 2 L^2) sqrt(EI / m) = 1.27 Hz, so 75 m/s is a speed
# parameter V / (2 f1 L) = 1.5, far above resonance). The model is linear, so the scale
# does not matter to the numerics it verifies.
name: verification
description: >
  Sprung mass (2 t, 1.3 GN/m) crossing a simply supported JIS 60 kg rail (20 m, 32 elements)
  at 75 m/s, and a 100 kg mass dropping 5 mm onto a 1 MN/m stopper.

dofs:
  # Vertical displacement of the rider (up positive). It starts at its static position on
  # the spring over the left support, where the rail does not deflect:
  # u = -m g / k = -2000 * 9.80665 / 1.3e9 = -1.5087e-5 m [D]; so no static solve is needed.
  - {name: rider, displacement: -1.508715384615385e-05, velocity: 0}
  # Vertical displacement of the dropping mass, released at rest 5 mm above the stopper.
  - {name: drop, displacement: 0, velocity: 0}

components:
  # --- part 1: sprung mass on a simply supported rail --------------------------------
  - type: beam_line
    name: rail
    x_start: 0
    element_length: 0.625        # 20 m / 32; equals the fastener spacing [E] 0.625 m
    elements: 32
    EI: 6.3654e6                 # E I = 206e9 Pa * 3090e-8 m^4, JIS 60 kg rail [S]
    mass_per_length: 60.8        # kg/m, JIS 60 kg rail [S]
    pinned_nodes: [0, 32]        # simply supported: deflection held at both ends
  - type: point_mass
    name: wheelset
    dof: rider
    mass: 2000                   # wheelset mass 2.0 t [P]
    gravity: 9.80665             # vertical-up DOF: gravity pulls along -z
  - type: moving_spring
    name: contact
    beam: rail
    rider: rider
    x0: 0                        # enters at the left support at t = 0
    speed: 75                    # 270 km/h [P]; leaves the span at t = 0.267 s
    stiffness: 1.3e9             # linearised Hertz tangent stiffness at 56.4 kN [D]
    damping: 0                   # undamped: a verification case
    window_elements: 4           # superset pattern, re-anchored every 3 elements (numerics.md)

  # --- part 2: a mass dropping onto a stopper -----------------------------------------
  - type: point_mass
    name: drop_mass
    dof: drop
    mass: 100                    # [E] a round number for the closed form
    gravity: 9.80665
  - type: gap_spring
    name: stopper
    a: drop
    b: ground
    gap: 0.005                   # free fall of 5 mm: impact at 0.0319 s, 0.313 m/s [D]
    side: negative               # closes when the mass moves down by more than the gap
    k_free: 0
    k_contact: 1.0e6             # [E]; contact lasts pi sqrt(m / k) = 31.4 ms [D]

integrator:
  method: ida
  t_end: 0.25                    # the rider is then at x = 18.75 m, still on the span
  output_interval: 1.0e-3
  ida:
    rtol: 1.0e-6
    atol: 1.0e-9
    max_order: 2                 # BDF3-5 are not A-stable: undamped modes force tiny steps
    event_location: true         # stop at each stopper closing/opening
    error_test: displacements_only   # q only: ~4x fewer steps here (numerics.md, prototype facts)
    linear_solver: klu
  newmark:                       # for --integrator newmark (the reference integrator)
    step: 1.0e-4                 # resolves the 128 Hz rider-on-spring mode (~80 steps/cycle)
    force_tolerance: 1.0e-6
    displacement_tolerance: 1.0e-12
    max_iterations: 20

static_start: false              # the initial state above is already static equilibrium

outputs:
  dofs: [rider, rail.w16, rail.r0, drop]   # rail.w16 = midspan deflection
  interval: 1.0e-3
