"""The Python module railquake (src/python): the residual, Jacobian and observables equal the
C++ values bit for bit (tests/problem_values.cpp prints them as hexadecimal floats), the
interface's shapes and types, and bad arguments giving a railquake.Error with the library's
message, never a crash."""
import math
import os
import subprocess

import numpy as np
import pytest
import scipy.sparse

import railquake

VALUES = os.environ.get("RAILQUAKE_PROBLEM_VALUES")
SMALL = ["fryba", "rocking_block", "yielding_block", "car_flange"]


def cpp_values(name, t, y, yp, tmp_path):
    state = tmp_path / "state.txt"
    state.write_text(f"{float(t).hex()}\n" + " ".join(float(v).hex() for v in y) + "\n" +
                     " ".join(float(v).hex() for v in yp) + "\n")
    out = subprocess.run([VALUES, name, str(state)], check=True, capture_output=True, text=True).stdout
    rows = {}
    for line in out.splitlines():
        key, *vals = line.split()
        rows[key] = np.array([float.fromhex(v) for v in vals])
    return rows


@pytest.mark.skipif(not VALUES, reason="RAILQUAKE_PROBLEM_VALUES (ctest sets it) not set")
@pytest.mark.parametrize("name", SMALL)
def test_python_equals_cpp_bit_for_bit(name, tmp_path):
    p = railquake.Problem(name)
    k = np.arange(p.n)
    y = p.y0 + 1e-4 * np.sin(1.0 + k)
    yp = p.yp0
    t = p.t0 + 0.1 * (p.t_end - p.t0)
    ref = cpp_values(name, t, y, yp, tmp_path)
    F = p.residual(t, y, yp)
    J = p.jacobian(t, y, yp, 250.0)
    obs = p.observe_array(t, y, yp)
    assert np.array_equal(F, ref["residual"])
    assert np.array_equal(J.data, ref["jacobian"])
    assert np.array_equal(obs, ref["observables"])


@pytest.mark.parametrize("name", SMALL)
def test_the_interface_has_its_shapes(name):
    p = railquake.Problem(name)
    assert p.y0.shape == (p.n,) and p.yp0.shape == (p.n,) and p.ids.shape == (p.n,)
    assert p.t_end > p.t0
    F = p.residual(p.t0, p.y0, p.yp0)
    # Consistent initial values (problem.h): |F| <= 1e-9 (1 + |F(y' = 0)|).
    F0 = p.residual(p.t0, p.y0, np.zeros(p.n))
    assert np.max(np.abs(F)) <= 1e-9 * (1 + np.max(np.abs(F0)))
    J = p.jacobian(p.t0, p.y0, p.yp0, 10.0)
    assert isinstance(J, scipy.sparse.csc_matrix) and J.shape == (p.n, p.n) and J.nnz == p.nnz
    obs = p.observe(p.t0, p.y0, p.yp0)
    assert list(obs) == p.observable_names and all(isinstance(v, float) for v in obs.values())
    assert p.roots(p.t0, p.y0, p.yp0).shape == (p.num_roots,)
    eff = p.accept_step(p.t0, p.y0, p.yp0)
    assert set(eff) == {"restart", "pattern_changed"}


def test_the_explicit_form_solves_the_residual():
    p = railquake.Problem("car_flange")
    yp = p.rhs(p.t0, p.y0)
    F = p.residual(p.t0, p.y0, yp)
    assert np.max(np.abs(F)) <= 1e-6  # forces of the car are ~1e5 N: 1e-11 relative
    J = p.rhs_jacobian(p.t0, p.y0)
    assert J.shape == (p.n, p.n)
    # Column 0 against a central difference (step 1e-7: error ~1e-7 of the column's scale).
    h = 1e-7
    e = np.zeros(p.n)
    e[0] = h
    fd = (p.rhs(p.t0, p.y0 + e) - p.rhs(p.t0, p.y0 - e)) / (2 * h)
    assert np.max(np.abs(fd - J[:, 0])) <= 1e-5 * (1 + np.max(np.abs(J[:, 0])))


def test_solve_runs_the_built_in_integrators_with_their_counters():
    p = railquake.Problem("fryba")
    for integrator, opts in (("ida", {"rtol": 1e-6}), ("newmark", {}), ("hht", {})):
        run = p.solve(integrator, t_end=0.3, **opts)
        s = run.summary
        assert s["ok"] and s["reason"] == "completed", s
        assert s["steps"] > 0 and s["residual_evaluations"] > 0 and s["jacobian_evaluations"] > 0
        assert run.y.shape == (len(run.t), p.n)
        assert set(run.observables) == set(p.observable_names)
        assert math.isclose(s["t_final"], 0.3, rel_tol=0, abs_tol=1e-9)
    # IDA and Newmark agree at midspan to the Newmark step's accuracy (h = T1/640:
    # relative error ~ (omega h)^2 / 12 at the first mode, about 1e-4; 1 % of the peak).
    a = p.solve("ida").observables["beam.w20"]
    b = p.solve("newmark").observables["beam.w20"]
    assert np.max(np.abs(a - b)) <= 1e-2 * np.max(np.abs(a))


def test_bad_arguments_raise_the_library_message(tmp_path):
    p = railquake.Problem("rocking_block")
    y, yp = p.y0, p.yp0
    with pytest.raises(railquake.ArgumentError, match="size 6"):
        p.residual(0.0, y[:-1], yp)
    with pytest.raises(railquake.ArgumentError, match="1-D array"):
        p.residual(0.0, np.zeros((2, 3)), yp)
    bad = y.copy()
    bad[2] = np.nan
    with pytest.raises(railquake.ArgumentError, match=r"y\[2\] is not finite"):
        p.residual(0.0, bad, yp)
    with pytest.raises(railquake.ArgumentError, match="t is not finite"):
        p.jacobian(float("inf"), y, yp, 1.0)
    with pytest.raises(railquake.ArgumentError, match="'step' is not an option of ida"):
        p.solve("ida", step=1e-3)
    with pytest.raises(railquake.ArgumentError, match="not one of ida, newmark, hht"):
        p.solve("rk45")
    with pytest.raises(railquake.ArgumentError, match="not a number"):
        p.solve("ida", rtol="tight")
    with pytest.raises(railquake.ArgumentError, match="rtol"):
        p.solve("ida", rtol=-1.0)
    with pytest.raises(TypeError):
        p.residual(0.0, ["a"] * 6, yp)  # numpy's own conversion error, not a crash
    with pytest.raises(railquake.InputError, match="/nonexistent/model.yaml"):
        railquake.Problem("/nonexistent/model.yaml")
    with pytest.raises(railquake.InputError, match="fryba"):  # the catalogue's names listed
        railquake.Problem("no_such_problem")
    with pytest.raises(railquake.ArgumentError):
        railquake.Problem(42)
    # A model file with an unknown key: the reader's file:line:column and rule.
    f = tmp_path / "bad.yaml"
    f.write_text("name: x\ndofs: [{name: a}]\ncomponents:\n  - {type: point_mass, dof: a, mass: 1, colour: red}\n"
                 "integrator: {t_end: 1}\n")
    with pytest.raises(railquake.InputError, match=r"bad.yaml:4:\d+.*colour"):
        railquake.Problem(str(f))
    assert issubclass(railquake.InputError, railquake.Error)


def test_scd_follows_the_mixed_convention():
    assert railquake.scd(1.0 + 1e-6, 1.0) == pytest.approx(-math.log10(1e-6 / 2.0))
    assert railquake.scd([0.0, 2.0], [0.0, 2.0]) == float("inf")
