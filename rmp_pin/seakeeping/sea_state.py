"""A short-term sea state: JONSWAP spectrum and optional ``cos-2s`` directional spreading."""

from __future__ import annotations

from dataclasses import dataclass

from rmp_pin.exceptions import ParameterError
from rmp_pin.seakeeping.wave_spectrum import Cos2sSpreading, JonswapSpectrum


@dataclass(frozen=True)
class SeaState:
    """Stationary irregular sea: ``Hs``, ``Tp``, peak enhancement and spreading.

    The spectrum is :class:`~rmp_pin.seakeeping.wave_spectrum.JonswapSpectrum` (``γ = 1`` is
    Pierson–Moskowitz/Bretschneider). Without a spreading exponent the sea is long-crested:
    every component travels in the mean direction.

    Attributes:
        significant_wave_height_m: ``Hs = 4 √m0`` [m], > 0.
        peak_period_s: ``Tp`` [s], > 0.
        peak_enhancement: JONSWAP ``γ`` [-], ≥ 1.
        spreading_exponent: ``s`` of ``cos-2s`` spreading [-], > 0, or ``None`` for a
            long-crested sea.
    """

    significant_wave_height_m: float
    peak_period_s: float
    peak_enhancement: float = 3.3
    spreading_exponent: float | None = None

    def __post_init__(self) -> None:
        try:
            spectrum = JonswapSpectrum(
                self.significant_wave_height_m, self.peak_period_s, self.peak_enhancement
            )
            if self.spreading_exponent is not None:
                Cos2sSpreading(self.spreading_exponent)
        except ParameterError as error:
            raise ParameterError(
                error.field, error.value, error.allowed, type(self).__name__
            ) from None
        for name in ("significant_wave_height_m", "peak_period_s", "peak_enhancement"):
            object.__setattr__(self, name, getattr(spectrum, name))

    @property
    def spectrum(self) -> JonswapSpectrum:
        """The wave-elevation spectrum."""
        return JonswapSpectrum(
            self.significant_wave_height_m, self.peak_period_s, self.peak_enhancement
        )

    @property
    def spreading(self) -> Cos2sSpreading | None:
        """The directional spreading, or ``None`` if long-crested."""
        if self.spreading_exponent is None:
            return None
        return Cos2sSpreading(self.spreading_exponent)

    def describe(self) -> dict[str, object]:
        """A JSON-serialisable description."""
        return {
            "significant_wave_height_m": self.significant_wave_height_m,
            "peak_period_s": self.peak_period_s,
            "peak_enhancement": self.peak_enhancement,
            "spreading_exponent": self.spreading_exponent,
        }
