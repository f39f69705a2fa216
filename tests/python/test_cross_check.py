"""Cross-check: scipy's Radau (an implicit Runge-Kutta method of order 5, code nobody here
wrote) on the explicit form of three small catalogue problems reproduces railquake's
committed reference solution (IDA at rtol 1e-8..1e-9, checked by Newmark:
benchmarks/problems/<name>/reference.json), over a window of each run, on the reference
grid. The windows keep the Debug build's run short (labelled slow); the tolerances are
stated per problem with their reason."""
import os
import sys

import numpy as np
import pytest

import railquake

SOURCE = os.environ.get("RAILQUAKE_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "benchmarks", "external"))
sys.path.insert(0, os.path.join(SOURCE, "benchmarks", "problems"))
import catalogue  # noqa: E402
import drivers  # noqa: E402

# name, window end [s], Radau rtol, tolerance on the channels [m or rad], why that size.
CASES = [
    # Free rocking from 0.15 rad through the first impact (0.577 s) onto the other corner.
    # The reference's own error there is ~1e-8 (IDA rtol 1e-10 against Newmark: 2.5e-5 mrad
    # over 1.2 s); Radau at rtol 1e-7 measured 1.9e-6 over 1 s; 1e-5 rad or m is 1e-4 of
    # the tilt.
    ("rocking_block", 0.7, 1e-7, 1e-5),
    # The Kobe record's strong part (the support cracks and yields): relative displacements
    # up to ~0.1 m in this window. The tri-linear law's history moves on accepted steps, so
    # a reversal is recorded at the end of the step that crosses it: Radau's steps (~3800
    # in 12 s, against IDA's ~18000 at rtol 1e-9) put that error at 1.8e-5 m (measured);
    # 5e-5 m = 0.05 mm, 2e-4 of the run's 237 mm peak.
    ("yielding_block", 12.0, 1e-8, 5e-5),
    # The car through the first cycle of the ramp: wheel lateral displacement and rise,
    # body sway and roll; measured 3e-8 m over 0.5 s at rtol 1e-6; 1e-5 m = 0.01 mm, far
    # below what a derailment verdict reads (70 mm).
    ("car_flange", 1.0, 1e-6, 1e-5),
]


@pytest.mark.parametrize("name,t_window,rtol,tol", CASES)
def test_radau_reproduces_the_reference(name, t_window, rtol, tol):
    meta, ref_t, ref_names, ref_vals = catalogue.load_reference(name)
    p = railquake.Problem(name)
    ch = catalogue.channels(p.observable_names)
    assert [p.observable_names[k] for k in ch] == ref_names
    run = drivers.run_scipy(p, "radau", rtol, rtol * 1e-3, catalogue.INTERVAL[name], t_end=p.t0 + t_window)
    assert run.status == "ok", run.message
    m = min(len(run.t), int(np.searchsorted(ref_t, p.t0 + t_window + 1e-9)))
    assert m > 10
    assert np.allclose(run.t[:m], ref_t[:m], atol=1e-9)
    err = np.max(np.abs(run.obs[:m][:, ch] - ref_vals[:m]))
    print(f"{name}: Radau rtol {rtol} over {t_window} s: max error {err:.3g} ({run.steps} steps, {run.cpu:.1f} s CPU)")
    assert err <= tol
