# A viaduct block on its yielding foundation under a strong near-fault record: the block of
# benchmarks/bench_integrators.cpp (run_block), 500 t on a tri-linear support of yield
# seismic coefficient kh = 0.6 and equivalent period Teq = 0.7 s (structure/trilinear.h,
# skeleton_from_block: Fy = kh m g = 2.94 MN, Ky = m (2 pi / Teq)^2 = 40.3 MN/m, K1 =
# Ky / 0.38 = 106 MN/m (an initial period of 0.43 s), Fc = 0.33 Fy, K3 = 0.02 Ky, dy =
# 73 mm), Takeda-type unloading (alpha 0.4), 5 % damping at K1, lateral only, driven
# through the support by the ground displacement of the 1995 Kobe JMA NS record (PEER
# RSN1106) scaled to 0.8 g (784.532 gal) and baseline corrected (degree 6), its full
# 149.98 s (7500 samples at 0.02 s).
#
# Physics. At 0.8 g the support cracks (dc = 9.2 mm) and yields (dy = 73 mm) in the
# strong-motion part of the record and the block reaches a relative displacement of
# 237 mm (+y; 92 mm towards -y), a ductility of 3.2, and keeps a residual displacement of
# 46 mm at the end (measured through BlockSupport::max_relative_displacement and the
# law's history, Debug build, December 2026); the result depends on the whole hysteretic
# path.
#
# What makes it hard: the tri-linear law's kinks (crack, yield, every reversal onto an
# unloading line and every zero crossing onto a reloading line) are discontinuities of the
# tangent stiffness that IDA steps through; the law's history moves only on accepted steps,
# so the result depends on the step sequence at each kink; and 150 s of record at rtol 1e-6
# is many steps for one DOF (a long, kinked, weakly damped run: a test of the step-size
# control, not of the linear algebra).
name: yielding block
description: >
  The 500 t viaduct block (kh 0.6, Teq 0.7 s, tri-linear) of bench_integrators run_block
  under Kobe JMA NS 1995 at 0.8 g, baseline corrected, 149.98 s.

dofs:
  - {name: block}              # the block's absolute lateral displacement [m]

components:
  - type: point_mass
    name: block mass
    dof: block
    mass: 500000
  - type: block_support
    name: support
    dof: block
    mass: 500000               # must equal the point_mass of the DOF
    seismic_coefficient: 0.6   # kh
    period: 0.7                # Teq [s]
    law: trilinear
    ground:
      motion:
        record: ../../../tests/data/records/kobe_jma_1995_ns_rsn1106.AT2
        pga_gal: 784.532       # 0.8 g
        baseline: true         # polynomial baseline, degree 6 (the default)
        quantity: displacement # the support moves with the ground

integrator:
  method: ida
  t_end: 149.98                # the record's duration, (7500 - 1) x 0.02 s
  output_interval: 1.0e-3
  ida:
    rtol: 1.0e-6

outputs:
  dofs: [block]
  interval: 1.0e-2
