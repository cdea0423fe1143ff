"""Level up-crossings of a signal: counted in the time domain, and Rice's spectral rate.

Graham's rigid-block model (:mod:`rmp_pin.graham.graham_block`) counts an MII at every up-crossing
of a force estimator over its threshold. For a stationary zero-mean Gaussian process with
one-sided spectral moments ``m0 = ∫ S(ω) dω`` (the variance) and ``m2 = ∫ ω² S(ω) dω``
(the variance of the derivative), Rice's formula (Rice 1944, "Mathematical analysis of
random noise", Bell Syst. Tech. J. 23, eq. 3.3-11) gives the mean number of up-crossings
of the level ``a`` per unit time:

    ν⁺(a) = (1 / 2π) √(m2 / m0) · exp(−a² / (2 m0)).

The two are checked against each other in ``tests/test_graham_block.py``.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from rmp_pin.exceptions import ParameterError


def rice_upcrossing_rate(m0: float, m2: float, level: float) -> float:
    """Mean up-crossing rate of ``level`` by a stationary zero-mean Gaussian process [1/s].

    ``ν⁺(a) = (1 / 2π) √(m2 / m0) exp(−a² / (2 m0))`` (Rice 1944; module docstring).

    Args:
        m0: Zeroth spectral moment, the process's variance [unit²], > 0.
        m2: Second spectral moment (ω in rad/s), the derivative's variance [unit²/s²], > 0.
        level: The level ``a`` [unit].
    """
    for name, value in (("m0", m0), ("m2", m2)):
        if not (value > 0.0 and math.isfinite(value)):
            raise ParameterError(name, value, "a finite moment > 0", "rice_upcrossing_rate")
    return math.sqrt(m2 / m0) / (2.0 * math.pi) * math.exp(-(level**2) / (2.0 * m0))


def upcrossing_times(time_s: ArrayLike, values: ArrayLike, level: float) -> NDArray[np.float64]:
    """Times at which ``values`` crosses ``level`` upward, linearly interpolated [s].

    A crossing is a pair of consecutive samples with ``values[k-1] <= level < values[k]``;
    its time is where the straight line between the two samples meets the level. A
    signal that starts above the level has not crossed it at the first sample.

    Args:
        time_s: Sample times [s], shape (n,), increasing.
        values: Signal, shape (n,). Infinite values count as beyond any finite level.
        level: The level.

    Returns:
        The crossing times, shape (number of crossings,).
    """
    t = np.asarray(time_s, dtype=float)
    x = np.asarray(values, dtype=float)
    if t.shape != x.shape or t.ndim != 1:
        raise ParameterError(
            "values", x.shape, f"the shape of time_s {t.shape}, 1-D", "upcrossing_times"
        )
    k = np.flatnonzero((x[:-1] <= level) & (x[1:] > level)) + 1
    x0, x1 = x[k - 1], x[k]
    with np.errstate(invalid="ignore", divide="ignore"):
        fraction = np.where(np.isfinite(x1), (level - x0) / (x1 - x0), 0.0)
    return t[k - 1] + fraction * (t[k] - t[k - 1])


__all__ = ["rice_upcrossing_rate", "upcrossing_times"]
