"""railquake problems for any integrator (benchmarks/problems/README.md).

    import railquake
    p = railquake.Problem("car_flange")          # a catalogue name, a model file or an entry file
    F = p.residual(p.t0, p.y0, p.yp0)            # numpy array, size p.n
    J = p.jacobian(p.t0, p.y0, p.yp0, cj=1e3)   # scipy.sparse.csc_matrix, dF/dy + cj dF/dy'
    run = p.solve("ida", rtol=1e-6)              # the built-in integrators

Every failure of the library is a railquake.Error (InputError: a file or name that does not
open, with its file:line:column and rule; ArgumentError: a wrong shape, a non-finite value,
an unknown option; NotAvailableError; EvaluationError and its RecoverableError: a component
rejected the state, retry with a shorter step) carrying the library's message.
"""
import numpy as _np

from ._railquake import (ArgumentError, Error, EvaluationError, InputError, NotAvailableError,
                         RecoverableError, __version__, _Problem)

__all__ = ["Problem", "Solution", "Error", "InputError", "ArgumentError", "NotAvailableError",
           "EvaluationError", "RecoverableError", "catalogue", "catalogue_dir", "scd", "__version__"]

# The component status of a residual: 0 ok, 1 recoverable (retry shorter), -1 fatal.
OK, RECOVERABLE, FATAL = 0, 1, -1


def catalogue():
    """The names of the catalogue's problems."""
    return _Problem.catalogue()


def catalogue_dir():
    """Where catalogue names are looked up ($RAILQUAKE_PROBLEMS, else the built-in folder)."""
    return _Problem.catalogue_dir()


class Solution:
    """A built-in integrator's run: t (k,), y (k, n), observables {name: (k,)}, summary dict."""

    def __init__(self, t, y, observables, summary):
        self.t, self.y, self.observables, self.summary = t, y, observables, summary

    def __repr__(self):
        s = self.summary
        return (f"Solution({s['integrator']}: {s['reason']}, {len(self.t)} outputs, "
                f"{s['steps']} steps, {s['cpu_seconds']:.3g} s CPU)")


class Problem:
    """A railquake problem F(t, y, y') = 0 (problem/problem.h)."""

    def __init__(self, path_or_name):
        if not isinstance(path_or_name, (str, bytes)) and not hasattr(path_or_name, "__fspath__"):
            raise ArgumentError(f"Problem: expected a path or a catalogue name, got {type(path_or_name).__name__}")
        import os
        self._p = _Problem(os.fsdecode(path_or_name))
        self._pattern = None
        self._epoch = None

    name = property(lambda self: self._p.name)
    source = property(lambda self: self._p.source)
    n = property(lambda self: self._p.n)
    t0 = property(lambda self: self._p.t0)
    t_end = property(lambda self: self._p.t_end)
    y0 = property(lambda self: self._p.y0, doc="consistent initial y (a copy)")
    yp0 = property(lambda self: self._p.yp0, doc="consistent initial y' (a copy)")
    ids = property(lambda self: self._p.ids, doc="1 differential, 0 algebraic")
    num_roots = property(lambda self: self._p.num_roots)
    observable_names = property(lambda self: list(self._p.observable_names))
    nnz = property(lambda self: self._p.nnz)
    pattern_epoch = property(lambda self: self._p.pattern_epoch)

    def residual(self, t, y, yp):
        """F(t, y, y'). A state a component rejects raises RecoverableError (a failure,
        EvaluationError); residual_status gives the status instead."""
        F, status = self._p.residual_status(float(t), y, yp)
        if status == RECOVERABLE:
            raise RecoverableError(f"residual: a component rejected the state at t = {t} (retry with a shorter step)")
        if status != OK:
            raise EvaluationError(f"residual: a component failed at the state at t = {t}")
        return F

    def residual_status(self, t, y, yp):
        """(F, status): status 0 ok, 1 recoverable (retry with a shorter step), -1 fatal."""
        return self._p.residual_status(float(t), y, yp)

    def pattern(self):
        """(indptr, indices) of the iteration matrix's CSC pattern in the current epoch."""
        return self._p.pattern()

    def jacobian(self, t, y, yp, cj):
        """dF/dy + cj dF/dy' as a scipy.sparse.csc_matrix (n x n)."""
        import scipy.sparse as sp
        values, status = self._p.jacobian_values(float(t), y, yp, float(cj))
        if status == FATAL:
            raise EvaluationError(f"jacobian: a component failed at t = {t}")
        if self._epoch != self._p.pattern_epoch or self._pattern is None:
            self._pattern = self._p.pattern()
            self._epoch = self._p.pattern_epoch
        indptr, indices = self._pattern
        return sp.csc_matrix((values, indices, indptr), shape=(self.n, self.n))

    def jacobian_values(self, t, y, yp, cj):
        """The values of dF/dy + cj dF/dy' in the order of pattern() (no scipy matrix built:
        for a caller that keeps the pattern until pattern_epoch changes)."""
        values, status = self._p.jacobian_values(float(t), y, yp, float(cj))
        if status == FATAL:
            raise EvaluationError(f"jacobian: a component failed at t = {t}")
        return values

    def roots(self, t, y, yp):
        return self._p.roots(float(t), y, yp)

    def accept_step(self, t, y, yp):
        """After every accepted step: {'restart': bool, 'pattern_changed': bool}."""
        return self._p.accept_step(float(t), y, yp)

    def reset(self):
        """Back to t0, every component's history cleared."""
        self._p.reset()
        self._pattern = None

    def observe(self, t, y, yp):
        """{name: value} of the named observables."""
        return dict(zip(self._p.observable_names, self._p.observe_values(float(t), y, yp).tolist()))

    def observe_array(self, t, y, yp):
        """The observables as an array, in observable_names order."""
        return self._p.observe_values(float(t), y, yp)

    def rhs(self, t, y):
        """y' = f(t, y) solved from F(t, y, y') = 0 (NotAvailableError with algebraic parts;
        RecoverableError where a component rejects the state)."""
        return self._p.rhs(float(t), y)

    def rhs_jacobian(self, t, y):
        """df/dy, dense (n x n)."""
        return self._p.rhs_jacobian(float(t), y)

    def solve(self, integrator="ida", **options):
        """Runs a built-in integrator ("ida", "newmark", "hht") on a fresh copy from
        (t0, y0, y'0); options are IdaOptions / NewmarkOptions fields by name (rtol, atol,
        max_order, step, hht_alpha, t_end, output_interval, ...)."""
        opts = []
        for k, v in options.items():
            if isinstance(v, bool):
                v = 1.0 if v else 0.0
            try:
                opts.append((str(k), float(v)))
            except (TypeError, ValueError):
                raise ArgumentError(f"solve: option {k} = {v!r} is not a number") from None
        t, y, o, summary = self._p.solve_raw(str(integrator), opts)
        names = self._p.observable_names
        return Solution(t, y, {name: o[:, k].copy() for k, name in enumerate(names)}, summary)

    def __repr__(self):
        return f"railquake.Problem({self.name!r}: n = {self.n}, t = [{self.t0}, {self.t_end}])"


def scd(value, reference, ratio=1.0):
    """Significant correct digits in the IVP Test Set's mixed convention,
    -log10 max_i |v_i - r_i| / (ratio + |r_i|), ratio = atol / rtol (1: the Test Set's
    default atol = rtol). Scalars or arrays; inf when they are equal."""
    v = _np.atleast_1d(_np.asarray(value, dtype=float))
    r = _np.atleast_1d(_np.asarray(reference, dtype=float))
    err = _np.max(_np.abs(v - r) / (ratio + _np.abs(r)))
    return float("inf") if err == 0 else float(-_np.log10(err))
