"""Physical constants, each defined once for the whole package."""

from __future__ import annotations

STANDARD_GRAVITY_MPS2 = 9.80665
"""Standard acceleration of gravity ``g_n`` [m/s²]: the value the 3rd CGPM (1901) declared
and ISO 80000-3 keeps. The person, Graham's block and the waves' dispersion relation all use
it (the thesis states no value). Local gravity differs by up to ±0.3 % (9.78 at the equator,
9.83 at the poles); set ``RmpParameters(gravity_mps2=...)`` for a particular place."""

__all__ = ["STANDARD_GRAVITY_MPS2"]
