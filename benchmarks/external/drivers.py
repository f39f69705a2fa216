"""External integrators on railquake problems (benchmarks/problems/README.md).

scipy's Radau, BDF and LSODA integrate the explicit form y' = f(t, y) of a problem
(Problem.rhs, Problem.rhs_jacobian), stepped one accepted step at a time so that the
problem's accepted-step call (the history of tri-linear supports, post-derailment
switches, coupling changes) is made after every accepted step, as IDA and Newmark make it;
a step that asks for a restart (a component switched its law) starts the solver afresh at
that point. Where a component rejects a state (railquake.RecoverableError: a contact
compressed past its range) the right-hand side returns NaN, which scipy's implicit solvers
take as a failed Newton iteration and answer with a shorter step. The observables are read
on the problem's output grid from the solver's dense output. A run that fails, raises or passes its CPU budget is kept as a failure, with why.

Debian 12's archive has no other DAE solver for Python (no assimulo, scikits.odes or
casadi); scipy.integrate.ode's 'vode' (BDF) is the same family as BDF here and is not added.
"""
import math
import time

import numpy as np
import scipy.integrate as si

SOLVERS = {"radau": si.Radau, "bdf": si.BDF, "lsoda": si.LSODA}


class Run:
    def __init__(self):
        self.t, self.obs = [], []
        self.status, self.message = "ok", ""
        self.steps = self.nfev = self.njev = self.nlu = self.restarts = 0
        self.cpu = math.nan


def output_grid(problem, interval, t_end):
    k = int(math.floor((t_end - problem.t0) / interval + 1e-9))
    return problem.t0 + interval * np.arange(k + 1)


def run_scipy(problem, solver, rtol, atol, interval, t_end=None, cpu_budget=math.inf, max_step=math.inf):
    """Integrates problem from (t0, y0) to t_end with scipy's `solver` ("radau", "bdf",
    "lsoda"); observables on the grid t0 + k interval. Returns a Run."""
    problem.reset()
    t_end = problem.t_end if t_end is None else t_end
    grid = output_grid(problem, interval, t_end)
    run = Run()
    import railquake

    def fun(tt, yy):
        try:
            return problem.rhs(tt, yy)
        except railquake.RecoverableError:
            return np.full(problem.n, np.nan)

    def jac(tt, yy):
        try:
            return problem.rhs_jacobian(tt, yy)
        except railquake.RecoverableError:
            return np.full((problem.n, problem.n), np.nan)

    cls = SOLVERS[solver]
    start = time.process_time()
    t, y = problem.t0, problem.y0
    next_out = 0

    def record(tt, yy):
        run.t.append(tt)
        run.obs.append(problem.observe_array(tt, yy, problem.rhs(tt, yy)))

    record(t, y)
    next_out = 1
    try:
        s = cls(fun, t, y, t_end, rtol=rtol, atol=atol, jac=jac, max_step=max_step)
        while s.status == "running":
            msg = s.step()
            if s.status == "failed":
                run.status, run.message = "failed", str(msg)
                break
            run.steps += 1
            dense = s.dense_output() if next_out < len(grid) and grid[next_out] <= s.t + 1e-12 else None
            while next_out < len(grid) and grid[next_out] <= s.t + 1e-12:
                record(grid[next_out], dense(grid[next_out]))
                next_out += 1
            eff = problem.accept_step(s.t, s.y, problem.rhs(s.t, s.y))
            if time.process_time() - start > cpu_budget:
                run.status, run.message = "budget", f"CPU budget of {cpu_budget} s passed at t = {s.t}"
                break
            if eff["restart"] and s.status == "running":
                run.nfev += s.nfev
                run.njev += s.njev
                run.nlu += getattr(s, "nlu", 0)
                run.restarts += 1
                s = cls(fun, s.t, s.y, t_end, rtol=rtol, atol=atol, jac=jac, max_step=max_step)
        run.nfev += s.nfev
        run.njev += s.njev
        run.nlu += getattr(s, "nlu", 0)
    except Exception as e:  # a railquake.Error from the problem, or scipy's own
        run.status, run.message = "failed", f"{type(e).__name__}: {e}"
    run.cpu = time.process_time() - start
    run.t = np.array(run.t)
    run.obs = np.array(run.obs) if run.obs else np.zeros((0, len(problem.observable_names)))
    return run


def run_builtin(problem, integrator, interval, t_end=None, **options):
    """A built-in integrator through Problem.solve, in the same Run form."""
    opts = dict(options)
    opts["output_interval"] = interval
    if t_end is not None:
        opts["t_end"] = t_end
    run = Run()
    try:
        sol = problem.solve(integrator, **opts)
    except Exception as e:
        run.status, run.message = "failed", f"{type(e).__name__}: {e}"
        run.t, run.obs = np.zeros(0), np.zeros((0, len(problem.observable_names)))
        return run
    s = sol.summary
    run.status = "ok" if s["ok"] else "failed"
    run.message = s["message"]
    run.steps, run.nfev, run.njev, run.nlu = s["steps"], s["residual_evaluations"], s["jacobian_evaluations"], s["linear_setups"]
    run.restarts = s["restarts"]
    run.cpu = s["cpu_seconds"]
    run.t = sol.t
    run.obs = np.column_stack([sol.observables[n] for n in problem.observable_names]) if len(sol.t) else \
        np.zeros((0, len(problem.observable_names)))
    return run
