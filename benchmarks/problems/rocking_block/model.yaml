# Free rocking of a rigid block: the block of tests/rocking_block_test.cpp, 1.0 m wide and
# 3.0 m tall (half-width b = 0.5 m, half-height h = 1.5 m), 3 t, standing on two Hertz
# corner contacts (G = 1e-10 m/N^(2/3): 0.1 um of sink under the whole weight) with
# regularised Coulomb friction (mu 0.8, sticking below 1e-4 m/s), released at rest tilted by
# 0.15 rad on its -y corner (positive roll lifts the +y corner).
#
# Physics. Between impacts the block pivots on one corner and follows Housner's (1963)
# large-angle rocking equation theta'' = -p^2 sin(alpha - theta) (alpha = atan(b / h) =
# 0.3218 rad, p = sqrt(3 g / (4 R)) = 2.154 rad/s, R = 1.581 m): from 0.15 rad the first
# impact (theta = 0) is at 0.5771 s (RK4; the run: 0.5771 s). At each impact the weight moves to
# the other corner. No coefficient of restitution is imposed: the Hertz corners are elastic
# and undamped, so the impact does not take the rocking energy away as Housner's rigid
# impact does; the block bounces on its corners, slides and what energy is lost goes into
# friction. Run on to 4 s (t_end: 4.0) the motion after the first impact is irregular: 9
# zero crossings of the roll, tilts of 0.006 to 0.095 rad between them, up to about 0.2 m
# of sliding (measured, Debug build, December 2026).
#
# The catalogue problem ends at 1.2 s, after the first impact (0.577 s) and the rocking on
# the other corner: the motion after the impacts is sensitive to every perturbation (two
# tight runs, IDA at rtol 1e-9 and Newmark at h = 2.5e-6 s, agree to 2e-8 m at 0.5 s,
# 3e-5 m at 1.0 s, 1.8e-3 m at 2 s and part by 0.19 m at 3 s), so no reference of the whole
# 4 s can be trusted to more than a digit (measured with benchmarks/problems/make-references'
# two settings, Release build, December 2026).
#
# What makes it hard: each impact switches a corner contact on and off (a kink in the
# residual), with a contact stiffness of ~5e11 N/m (under the weight) against a rocking
# mode of 2 rad/s (a stiff problem whose step size must collapse at each impact and grow
# again after it), and excites the corners' undamped kHz contact vibration, which the error
# test on every variable (error_test: all) then follows; the friction's tanh at 1e-4 m/s is
# a second stiff nonlinearity at every stick-slip transition; the rotations are finite (the
# lever arms turn with the block).
name: rocking block
description: >
  Free rocking of a 1.0 x 3.0 m, 3 t rigid block on two Hertz corner contacts with friction
  (tests/rocking_block_test.cpp), released at rest from a tilt of 0.15 rad; 1.2 s: the first
  impact and the swing onto the
  other corner (to -0.095 rad).

components:
  - type: rocking_block
    name: block                # DOFs block.y, block.z, block.roll
    width: 1.0
    height: 3.0
    mass: 3000
    hertz_G: 1.0e-10           # m/N^(2/3)
    friction: 0.8
    slip_speed: 1.0e-4         # m/s
    initial_tilt: 0.15         # rad, < alpha = 0.3218 (pivot on the -y corner)

integrator:
  method: ida
  t_end: 1.2                 # the first impact and the rocking after it (see above)
  output_interval: 1.0e-3
  ida:
    rtol: 1.0e-6
    atol: 1.0e-10              # the corners' 0.1 um Hertz sink must be resolved
    error_test: all            # the impacts are in the velocities

outputs:
  dofs: [block.y, block.z, block.roll]
  interval: 1.0e-3
