"""SLSQP whose finite differences are evaluated in batches (one model call per gradient).

scipy's SLSQP approximates the gradient of the objective and the Jacobian of each
constraint by forward differences, one operating point per call. Here the function of
the operating point is a :class:`PointCache`: values of a vectorised function, computed
for several points in one call and kept by the exact bytes of the point. The objective's
differences go through scipy's ``workers`` hook, the constraints' through a Jacobian
that is scipy's own (``approx_derivative``, 2-point, absolute step ``EPSILON``, the
bounds respected exactly as SLSQP does it), given the same hook. The numbers are the
ones SLSQP computes without it; only the evaluations are grouped.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.optimize._numdiff import approx_derivative

#: SLSQP's default finite-difference step (``eps``, absolute): sqrt of machine epsilon.
EPSILON = float(np.sqrt(np.finfo(float).eps))


class PointCache:
    """``values(U (k, d)) -> list of k results``, evaluated once per distinct point.

    ``project(z)`` is the part of a variable vector the function depends on (default
    all of it); points are kept by the exact bytes of their projection.
    """

    def __init__(self, values: Callable[[np.ndarray], list], project=None):
        self.values = values
        self.project = project or (lambda z: z)
        self.store: dict[bytes, object] = {}

    def _key(self, z) -> tuple[bytes, np.ndarray]:
        u = np.ascontiguousarray(self.project(np.asarray(z, dtype=float)), dtype=float)
        return u.tobytes(), u

    def prefetch(self, Z) -> None:
        """Evaluate every point of Z not seen yet, all in one call."""
        missing: dict[bytes, np.ndarray] = {}
        for z in Z:
            key, u = self._key(z)
            if key not in self.store:
                missing.setdefault(key, u)
        if missing:
            out = self.values(np.array(list(missing.values())))
            self.store.update(zip(missing, out, strict=True))

    def __call__(self, z):
        key, u = self._key(z)
        if key not in self.store:
            self.store[key] = self.values(u[None, :])[0]
        return self.store[key]

    def map(self, f, iterable) -> list:
        """A ``workers`` map for scipy: the points prefetched together, then ``f`` on each."""
        points = [np.array(z, dtype=float, copy=True) for z in iterable]
        self.prefetch(points)
        return [f(z) for z in points]


def batched_jacobian(fun, cache: PointCache, bounds) -> Callable:
    """SLSQP's own forward-difference Jacobian of constraint ``fun``, its points prefetched.

    ``bounds`` are SLSQP's ``[(lo, hi), ...]`` (None for unbounded).
    """
    lb = np.array([-np.inf if lo is None else float(lo) for lo, _ in bounds])
    ub = np.array([np.inf if hi is None else float(hi) for _, hi in bounds])

    def jac(x, *args):
        if (x < lb).any() or (x > ub).any():  # SLSQP clips a step beyond the bounds
            x = np.clip(x, lb, ub)
        return approx_derivative(
            fun,
            x,
            method="2-point",
            abs_step=EPSILON,
            args=args,
            bounds=(lb, ub),
            workers=cache.map,
        )

    return jac
