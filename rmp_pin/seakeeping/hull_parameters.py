"""Main dimensions and roll properties of a ship hull, as the closed-form responses need them.

The heave and pitch transfer functions of :mod:`rmp_pin.seakeeping.ship_response` model the hull
as a
homogeneously loaded box of length ``L``, effective breadth ``B = C_B B0`` and draught ``T``
(Jensen, Mansour & Olsen 2004). Roll is a one-degree-of-freedom oscillator whose
natural period comes from the metacentric height and the roll radius of gyration.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import cast

import numpy as np

from rmp_pin.constants import STANDARD_GRAVITY_MPS2
from rmp_pin.exceptions import ParameterError

ROLL_GYRATION_RATIO_DEFAULT = 0.4
"""Default roll radius of gyration, including added inertia, as a fraction of the beam ``B0``.

Typical of monohulls: the IMO weather criterion (Intact Stability Code, Res. A.749(18))
estimates the roll period as ``T = 2 C B0 / √GM`` with
``C = 0.373 + 0.023 B0/T − 0.043 L/100`` (about 0.37–0.43), which is
``r_xx = C B0 √g / π ≈ 0.37–0.43 B0``.
"""


@dataclass(frozen=True)
class HullParameters:
    """Hull dimensions and roll properties.

    Attributes:
        length_m: Length ``L`` [m] (waterline length, or length between perpendiculars).
        beam_m: Moulded beam ``B0`` [m] at the waterline.
        draught_m: Mean draught ``T`` [m].
        block_coefficient: ``C_B = ∇ / (L B0 T)`` [-], in (0, 1].
        metacentric_height_m: Transverse metacentric height ``GM`` [m], > 0.
        roll_gyration_radius_m: Roll radius of gyration ``r_xx`` including added inertia [m];
            ``None`` means ``0.4 B0``.
        roll_damping_ratio: Roll damping as a fraction of critical, ``ζ`` [-], in (0, 1).
    """

    length_m: float
    beam_m: float
    draught_m: float
    block_coefficient: float
    metacentric_height_m: float
    roll_gyration_radius_m: float | None = None
    roll_damping_ratio: float = 0.1

    def __post_init__(self) -> None:
        owner = type(self).__name__
        for name in ("length_m", "beam_m", "draught_m", "metacentric_height_m"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0.0):
                raise ParameterError(name, value, "a finite length > 0 [m]", owner)
            object.__setattr__(self, name, float(value))
        if not (np.isfinite(self.block_coefficient) and 0.0 < self.block_coefficient <= 1.0):
            raise ParameterError(
                "block_coefficient",
                self.block_coefficient,
                "0 < C_B ≤ 1 (a box is 1; ships are about 0.45–0.85)",
                owner,
            )
        object.__setattr__(self, "block_coefficient", float(self.block_coefficient))
        radius = self.roll_gyration_radius_m
        if radius is None:
            radius = ROLL_GYRATION_RATIO_DEFAULT * self.beam_m
        if not (np.isfinite(radius) and radius > 0.0):
            raise ParameterError(
                "roll_gyration_radius_m",
                radius,
                "a finite radius > 0 [m] (about 0.4 × beam), or None",
                owner,
            )
        object.__setattr__(self, "roll_gyration_radius_m", float(radius))
        if not (np.isfinite(self.roll_damping_ratio) and 0.0 < self.roll_damping_ratio < 1.0):
            raise ParameterError(
                "roll_damping_ratio",
                self.roll_damping_ratio,
                "0 < ζ < 1 (ships with bilge keels: about 0.05–0.2)",
                owner,
            )
        object.__setattr__(self, "roll_damping_ratio", float(self.roll_damping_ratio))
        if self.draught_m >= self.length_m or self.beam_m >= self.length_m:
            raise ParameterError(
                "length_m", self.length_m, "a length larger than the beam and the draught", owner
            )

    @property
    def effective_breadth_m(self) -> float:
        """``B = C_B B0`` [m], the breadth of the equivalent box (Jensen et al. 2004)."""
        return self.block_coefficient * self.beam_m

    @property
    def roll_natural_frequency_radps(self) -> float:
        """``ω_φ = √(g GM) / r_xx`` [rad/s]."""
        radius = cast(float, self.roll_gyration_radius_m)  # resolved in __post_init__
        return math.sqrt(STANDARD_GRAVITY_MPS2 * self.metacentric_height_m) / radius

    @property
    def roll_natural_period_s(self) -> float:
        """``T_φ = 2π r_xx / √(g GM)`` [s] (undamped)."""
        return 2.0 * math.pi / self.roll_natural_frequency_radps

    @property
    def displacement_m3(self) -> float:
        """Displaced volume ``∇ = C_B L B0 T`` [m³]."""
        return self.block_coefficient * self.length_m * self.beam_m * self.draught_m

    def describe(self) -> dict[str, object]:
        """A JSON-serialisable description."""
        return {
            "length_m": self.length_m,
            "beam_m": self.beam_m,
            "draught_m": self.draught_m,
            "block_coefficient": self.block_coefficient,
            "metacentric_height_m": self.metacentric_height_m,
            "roll_gyration_radius_m": self.roll_gyration_radius_m,
            "roll_damping_ratio": self.roll_damping_ratio,
            "roll_natural_period_s": self.roll_natural_period_s,
        }
