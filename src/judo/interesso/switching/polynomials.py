"""A control's polynomial on one interval, from its node values (plain arrays, no symbolic
model): evaluated anywhere and integrated, for the switch estimates of
:mod:`judo.interesso.switching.switches` and :mod:`judo.interesso.switching.held`.

>>> import numpy as np
>>> from judo.interesso.switching.polynomials import integral_of, interpolant
>>> support, values = np.array([0.0, 1.0, 2.0]), np.array([0.0, 1.0, 4.0])
>>> round(float(interpolant(support, values, np.array([3.0]))[0]), 12)
9.0
>>> round(integral_of(support, values, 0.0, 3.0), 12)
9.0
"""

from __future__ import annotations

import numpy as np

from judo.interesso.points import barycentric_weights

__all__ = ["integral_of", "interpolant"]


def interpolant(support: np.ndarray, values: np.ndarray, t: np.ndarray) -> np.ndarray:
    """The interpolating polynomial through (support, values), evaluated at ``t`` anywhere
    (also outside its interval, to continue an arc).

    >>> import numpy as np
    >>> from judo.interesso.switching.polynomials import interpolant
    >>> interpolant(np.array([0.0, 1.0]), np.array([1.0, 3.0]), np.array([0.5, 2.0])).tolist()
    [2.0, 5.0]
    """
    if support.size == 1:
        return np.full(np.shape(t), float(values[0]))
    weights = barycentric_weights(support)
    t = np.atleast_1d(np.asarray(t, dtype=float))
    difference = t[:, None] - support[None, :]
    exact = difference == 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        terms = weights / difference
        result = (terms @ values) / terms.sum(axis=1)
    rows, columns = np.nonzero(exact)
    result[rows] = values[columns]
    return result


def integral_of(support: np.ndarray, values: np.ndarray, a: float, b: float) -> float:
    """The integral of the interval's polynomial over [a, b], by Gauss-Legendre (exact).

    >>> import numpy as np
    >>> from judo.interesso.switching.polynomials import integral_of
    >>> round(integral_of(np.array([0.0, 1.0]), np.array([0.0, 1.0]), 0.0, 2.0), 12)
    2.0
    """
    x, w = np.polynomial.legendre.leggauss(max(support.size, 1) + 1)
    t = 0.5 * (a + b) + 0.5 * (b - a) * x
    return float(0.5 * (b - a) * w @ interpolant(support, values, t))
