"""ISO 2631-1:1997 frequency weighting ``W_f`` (motion sickness), as the standard's filter.

ISO 2631-1:1997, *Mechanical vibration and shock — Evaluation of human exposure to
whole-body vibration — Part 1: General requirements*, Annex A, defines every frequency
weighting as the product of four analogue transfer functions of ``s = 2πif``:

* band limiting, a 2nd-order Butterworth high-pass at ``f1`` and low-pass at ``f2``
  (``Q1 = Q2 = 1/√2``):
  ``H_h = s² / (s² + ω1 s/Q1 + ω1²)``, ``H_l = ω2² / (s² + ω2 s/Q2 + ω2²)``;
* the acceleration–velocity transition
  ``H_t = (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²)`` (``f3 = ∞`` for ``W_f``: no zero);
* the upward step
  ``H_s = (s² + ω5 s/Q5 + ω5²) / (s² + ω6 s/Q6 + ω6²)``.

``W_f`` (vertical, motion sickness; ISO 2631-1 Table A.2 parameters):
``f1 = 0.08 Hz``, ``f2 = 0.63 Hz``, ``f3 = ∞``, ``f4 = 0.25 Hz``, ``Q4 = 0.86``,
``f5 = 0.0625 Hz``, ``Q5 = 0.80``, ``f6 = 0.1 Hz``, ``Q6 = 0.80``.

The step is written with unit gain at high frequency: that normalisation reproduces the
standard's tabulated one-third-octave factors of ``W_f`` (peak 1.006 at 0.16 Hz;
``tests/rmp_pin/comfort/test_frequency_weighting.py`` checks all 24 bands from 0.02 to 4 Hz
to 0.2 dB). The other normalisation (unit gain at low frequency) would be 8.2 dB
(``(f6/f5)² = 2.56``) above every tabulated value. *Provenance:* the parameters and the
table are those of ISO 2631-1:1997 Annex A (Table A.2) and Table 3 as recalled; neither
was checked against a printed copy of the standard. **The nine parameters are
corroborated** by an independent public implementation of BS 6841:1987's ``W_f`` (the
same motion-sickness weighting; ``cseats/Footfall_app_data``,
``footfall-data-master/matlab/bs6841bandlimit.m``, 2002: ``f = [0.08, 0.63, ∞, 0.25,
0.0625, 0.1] Hz``, ``Q = [0.71, 0.86, 0.80, 0.80]``), read on 2026-12-16: every value
agrees. **The one-third-octave table stays unconfirmed**; the test's agreement of the
two independent sets (within 0.1 dB in 23 of 24 bands) is the check of their
consistency.

Time domain: each section is mapped to a digital biquad by the bilinear transform
(:func:`scipy.signal.bilinear_zpk`, no pre-warping) and the record is filtered by
:func:`scipy.signal.sosfilt`. For sampling rates far above ``f2`` the digital response
equals the analogue one closely: at 100 Hz within 0.01 dB below 1 Hz and 0.2 dB at 4 Hz,
where ``W_f`` is already −80 dB.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import signal

from rmp_pin.exceptions import ParameterError

BUTTERWORTH_Q = 1.0 / math.sqrt(2.0)
"""``Q1 = Q2`` of the band-limiting filters (ISO 2631-1 Annex A)."""


@dataclass(frozen=True)
class Iso2631Weighting:
    """An ISO 2631-1 Annex A frequency weighting (defaults: ``W_f``, motion sickness).

    Attributes:
        high_pass_hz: ``f1`` [Hz], > 0.
        low_pass_hz: ``f2`` [Hz], > ``f1``.
        transition_hz: ``f4`` [Hz], > 0.
        transition_q: ``Q4`` [-], > 0.
        step_zero_hz: ``f5`` [Hz], > 0.
        step_zero_q: ``Q5`` [-], > 0.
        step_pole_hz: ``f6`` [Hz], > 0.
        step_pole_q: ``Q6`` [-], > 0.
    """

    high_pass_hz: float = 0.08
    low_pass_hz: float = 0.63
    transition_hz: float = 0.25
    transition_q: float = 0.86
    step_zero_hz: float = 0.0625
    step_zero_q: float = 0.80
    step_pole_hz: float = 0.1
    step_pole_q: float = 0.80

    def __post_init__(self) -> None:
        for name, value in vars(self).items():
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0.0):
                raise ParameterError(name, value, "a finite value > 0", type(self).__name__)
        if not self.low_pass_hz > self.high_pass_hz:
            raise ParameterError(
                "low_pass_hz",
                self.low_pass_hz,
                f"> high_pass_hz = {self.high_pass_hz}",
                type(self).__name__,
            )

    def _sections(self) -> list[tuple[list[float], list[float]]]:
        """Analogue biquads ``(b, a)`` in powers of ``s`` (highest first), module docstring."""
        w1, w2, w4, w5, w6 = (
            2.0 * math.pi * f
            for f in (
                self.high_pass_hz,
                self.low_pass_hz,
                self.transition_hz,
                self.step_zero_hz,
                self.step_pole_hz,
            )
        )
        q = BUTTERWORTH_Q
        return [
            ([1.0, 0.0, 0.0], [1.0, w1 / q, w1**2]),
            ([0.0, 0.0, w2**2], [1.0, w2 / q, w2**2]),
            ([0.0, 0.0, w4**2], [1.0, w4 / self.transition_q, w4**2]),
            ([1.0, w5 / self.step_zero_q, w5**2], [1.0, w6 / self.step_pole_q, w6**2]),
        ]

    def response(self, frequency_hz: ArrayLike) -> NDArray[np.complex128]:
        """The analogue transfer function ``W(2πif)`` [-] (module docstring).

        Args:
            frequency_hz: Frequencies [Hz], any shape, ≥ 0.
        """
        s = 2j * math.pi * np.asarray(frequency_hz, dtype=float)
        out = np.ones_like(s)
        for b, a in self._sections():
            out = out * np.polyval(b, s) / np.polyval(a, s)
        return out

    def gain(self, frequency_hz: ArrayLike) -> NDArray[np.float64]:
        """``|W(2πif)|`` [-]."""
        return np.abs(self.response(frequency_hz))

    def digital_sos(self, sample_rate_hz: float) -> NDArray[np.float64]:
        """Second-order sections of the bilinear-transformed filter at ``sample_rate_hz``.

        Raises:
            ParameterError: If the sampling rate is not above ``4 f2`` (the bilinear map
                would distort the band).
        """
        if not (math.isfinite(sample_rate_hz) and sample_rate_hz > 4.0 * self.low_pass_hz):
            raise ParameterError(
                "sample_rate_hz",
                sample_rate_hz,
                f"a finite rate > 4 × f2 = {4.0 * self.low_pass_hz:g} Hz",
                type(self).__name__,
            )
        sections = []
        for b, a in self._sections():
            zeros = np.roots(np.trim_zeros(b, "f"))
            poles = np.roots(a)
            gain = np.trim_zeros(b, "f")[0] / a[0]
            z, p, k = signal.bilinear_zpk(zeros, poles, gain, sample_rate_hz)
            sos = signal.zpk2sos(z, p, k)
            sections.append(sos)
        return np.vstack(sections)

    def filter(self, values: ArrayLike, sample_period_s: float) -> NDArray[np.float64]:
        """The weighted signal ``a_w(t)`` of a uniformly sampled record (zero initial state).

        Args:
            values: The record, shape (n,) [any unit; the output has the same].
            sample_period_s: Sampling period [s], > 0.
        """
        if not (math.isfinite(sample_period_s) and sample_period_s > 0.0):
            raise ParameterError(
                "sample_period_s", sample_period_s, "a finite period > 0 s", type(self).__name__
            )
        return np.asarray(
            signal.sosfilt(self.digital_sos(1.0 / sample_period_s), np.asarray(values, float)),
            dtype=float,
        )


W_F = Iso2631Weighting()
"""ISO 2631-1 ``W_f``, the motion-sickness weighting of vertical acceleration."""

__all__ = ["BUTTERWORTH_Q", "W_F", "Iso2631Weighting"]
