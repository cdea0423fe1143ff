"""Explicit Runge–Kutta integration of the person's state on its configuration manifold.

The configuration contains the hip's unit quaternion, so a step cannot add increments
to ``q``. rmp-pin uses Runge–Kutta–Munthe-Kaas (RKMK): every stage is written as
``q = q₀ ⊕ ψ`` with ``ψ`` in the tangent space at ``q₀``, and the stage derivative of ``ψ``
is the velocity mapped through the inverse of the right Jacobian of SO(3) for the hip
block,

    ψ̇_hip = ω + ½ ψ × ω + c(θ) ψ × (ψ × ω),   c(θ) = (1 − (θ/2) cot(θ/2)) / θ²,

(identity for the Euclidean joints). The quaternion is only ever multiplied by unit
quaternions ``exp(ψ)``, so it stays unit to rounding, and the method keeps the order of
the underlying tableau (4 for RK4).

Two integrators:

* :class:`Rk4` — the classical fixed-step fourth-order method.
* :class:`CashKarp45` — adaptive, the embedded 5(4) Cash–Karp pair with the step control
  of *Numerical Recipes* ``rkqs``, which the thesis used (§3.4).
"""

from __future__ import annotations

import abc
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from rmp_pin.exceptions import ParameterError, SimulationError
from rmp_pin.person.model import V_HIP, RmpModel

AccelerationFunction = Callable[
    [float, NDArray[np.float64], NDArray[np.float64]], NDArray[np.float64]
]
"""``accel(t, q_person, v_person) -> a_person``."""


_HIP = tuple(range(V_HIP.start, V_HIP.stop))


def dexpinv_hip(psi: NDArray[np.float64], velocity: NDArray[np.float64]) -> NDArray[np.float64]:
    """Map a person velocity to the derivative of its tangent coordinates ``ψ``.

    ``ψ̇_hip = ω + ½ ψ × ω + c(θ) ψ × (ψ × ω)`` (module docstring); identity elsewhere.
    Written on Python floats: on 3-vectors that is several times faster than numpy.
    """
    out = velocity.copy()
    i, j, k = _HIP
    px, py, pz = float(psi[i]), float(psi[j]), float(psi[k])
    theta2 = px * px + py * py + pz * pz
    if theta2 < 1e-16:
        return out
    if not math.isfinite(theta2):
        raise SimulationError("the hip's rotation became non-finite: the state diverged")
    if theta2 < 1e-6:
        c = 1.0 / 12.0 + theta2 / 720.0
    else:
        theta = math.sqrt(theta2)
        half = 0.5 * theta
        c = (1.0 - half * math.cos(half) / math.sin(half)) / theta2
    wx, wy, wz = float(velocity[i]), float(velocity[j]), float(velocity[k])
    ax, ay, az = py * wz - pz * wy, pz * wx - px * wz, px * wy - py * wx  # ψ × ω
    bx, by, bz = py * az - pz * ay, pz * ax - px * az, px * ay - py * ax  # ψ × (ψ × ω)
    out[i] = wx + 0.5 * ax + c * bx
    out[j] = wy + 0.5 * ay + c * by
    out[k] = wz + 0.5 * az + c * bz
    return out


@dataclass(frozen=True)
class _Tableau:
    a: tuple[tuple[float, ...], ...]
    b: tuple[float, ...]
    c: tuple[float, ...]
    b_low: tuple[float, ...] | None = None  # embedded lower-order weights


_RK4 = _Tableau(
    a=((), (0.5,), (0.0, 0.5), (0.0, 0.0, 1.0)),
    b=(1 / 6, 1 / 3, 1 / 3, 1 / 6),
    c=(0.0, 0.5, 0.5, 1.0),
)

_CASH_KARP = _Tableau(
    a=(
        (),
        (1 / 5,),
        (3 / 40, 9 / 40),
        (3 / 10, -9 / 10, 6 / 5),
        (-11 / 54, 5 / 2, -70 / 27, 35 / 27),
        (1631 / 55296, 175 / 512, 575 / 13824, 44275 / 110592, 253 / 4096),
    ),
    b=(37 / 378, 0.0, 250 / 621, 125 / 594, 0.0, 512 / 1771),
    c=(0.0, 1 / 5, 3 / 10, 3 / 5, 1.0, 7 / 8),
    b_low=(2825 / 27648, 0.0, 18575 / 48384, 13525 / 55296, 277 / 14336, 1 / 4),
)


def _combine(
    weights: tuple[float, ...], vectors: list[NDArray[np.float64]], like: NDArray[np.float64]
) -> NDArray[np.float64]:
    """``Σ w_i k_i`` over the nonzero weights (a zero vector shaped like ``like`` if none)."""
    total = np.zeros_like(like)
    for w, k in zip(weights, vectors, strict=False):
        if w != 0.0:
            total += w * k
    return total


def _rkmk_step(
    rmp: RmpModel,
    tableau: _Tableau,
    accel: AccelerationFunction,
    t: float,
    q: NDArray[np.float64],
    v: NDArray[np.float64],
    h: float,
    a1: NDArray[np.float64] | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64] | None]:
    """One RKMK step; returns ``(q, v, error_estimate_or_None)``.

    ``a1`` is the acceleration at ``(t, q, v)`` if the caller already has it.
    """
    kq: list[NDArray[np.float64]] = []
    ka: list[NDArray[np.float64]] = []
    for row, c in zip(tableau.a, tableau.c, strict=False):
        if not row and a1 is not None:
            kq.append(v)
            ka.append(a1)
            continue
        if row:
            psi = h * _combine(row, kq, v)
            vel = v + h * _combine(row, ka, v)
            q_stage = rmp.integrate_person(q, psi)
            kq.append(dexpinv_hip(psi, vel))
        else:
            vel, q_stage = v, q
            kq.append(v)
        ka.append(accel(t + c * h, q_stage, vel))
    dpsi = h * _combine(tableau.b, kq, v)
    dv = h * _combine(tableau.b, ka, v)
    error = None
    if tableau.b_low is not None:
        diff = tuple(b - bl for b, bl in zip(tableau.b, tableau.b_low, strict=False))
        error = np.concatenate([h * _combine(diff, kq, v), h * _combine(diff, ka, v)])
    return rmp.integrate_person(q, dpsi), v + dv, error


def _rk4_step(
    rmp: RmpModel,
    accel: AccelerationFunction,
    t: float,
    q: NDArray[np.float64],
    v: NDArray[np.float64],
    h: float,
    a1: NDArray[np.float64] | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The RK4 tableau of :func:`_rkmk_step`, unrolled (same arithmetic, less overhead)."""
    half = 0.5 * h
    if a1 is None:
        a1 = accel(t, q, v)
    psi2 = half * v
    v2 = v + half * a1
    a2 = accel(t + half, rmp.integrate_person(q, psi2), v2)
    k2 = dexpinv_hip(psi2, v2)
    psi3 = half * k2
    v3 = v + half * a2
    a3 = accel(t + half, rmp.integrate_person(q, psi3), v3)
    k3 = dexpinv_hip(psi3, v3)
    psi4 = h * k3
    v4 = v + h * a3
    a4 = accel(t + h, rmp.integrate_person(q, psi4), v4)
    k4 = dexpinv_hip(psi4, v4)
    sixth = h / 6.0
    # ``sixth (v + 2 (k2 + k3) + k4)`` and ``v + sixth (a1 + 2 (a2 + a3) + a4)``, in place
    # on one fresh array each: the same operations, fewer temporaries.
    dpsi = k2 + k3
    dpsi *= 2.0
    dpsi += v
    dpsi += k4
    dpsi *= sixth
    v_new = a2 + a3
    v_new *= 2.0
    v_new += a1
    v_new += a4
    v_new *= sixth
    v_new += v
    return rmp.integrate_person(q, dpsi), v_new


class Integrator(abc.ABC):
    """Advances ``(q_person, v_person)`` from ``t`` to ``t + duration`` (abstract)."""

    #: Fractions of a step at which the acceleration is evaluated (for pre-sampling).
    stage_fractions: tuple[float, ...] = ()

    @abc.abstractmethod
    def advance(
        self,
        rmp: RmpModel,
        accel: AccelerationFunction,
        t: float,
        q: NDArray[np.float64],
        v: NDArray[np.float64],
        duration: float,
        first_acceleration: NDArray[np.float64] | None = None,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Integrate over ``duration`` [s]; returns the new ``(q, v)``.

        ``first_acceleration``, if given, is ``accel(t, q, v)``, which the caller already
        computed (it saves one dynamics evaluation per call).
        """

    def describe(self) -> dict[str, object]:
        """JSON-serialisable description for a trial's metadata."""
        return {"type": type(self).__name__}


@dataclass(frozen=True)
class Rk4(Integrator):
    """Classical fourth-order Runge–Kutta (RKMK form) with a fixed step.

    Attributes:
        step_s: Largest step [s]; each ``advance`` uses ``ceil(duration / step_s)`` equal steps.
    """

    step_s: float = 0.005
    stage_fractions = _RK4.c

    def __post_init__(self) -> None:
        if not (0.0 < self.step_s <= 0.1):
            raise ParameterError("step_s", self.step_s, "0 < value <= 0.1 s", "Rk4")

    def steps_for(self, duration: float) -> int:
        """Number of equal steps used to cover ``duration`` [s]."""
        return max(1, int(np.ceil(duration / self.step_s - 1e-9)))

    def advance(
        self,
        rmp: RmpModel,
        accel: AccelerationFunction,
        t: float,
        q: NDArray[np.float64],
        v: NDArray[np.float64],
        duration: float,
        first_acceleration: NDArray[np.float64] | None = None,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Integrate with equal RK4 steps."""
        n = self.steps_for(duration)
        h = duration / n
        for k in range(n):
            q, v = _rk4_step(rmp, accel, t + k * h, q, v, h, first_acceleration)
            first_acceleration = None
        return q, v

    def describe(self) -> dict[str, object]:
        """Type and step."""
        return {"type": "Rk4", "step_s": self.step_s}


@dataclass(frozen=True)
class CashKarp45(Integrator):
    """Adaptive Cash–Karp 5(4) with *Numerical Recipes* ``rkqs`` step control.

    The error of a step is the max over components of ``|e_i| / (atol + rtol |x_i|)``,
    ``e`` the difference of the embedded solutions in ``(ψ, v)`` and ``x`` the joint
    positions (1 rad for the hip's three axes) and velocities; a step is accepted when
    the error is ≤ 1.

    Attributes:
        rtol: Relative tolerance.
        atol: Absolute tolerance [rad, m, rad/s, m/s].
        initial_step_s: First trial step [s].
        min_step_s: Smallest step before giving up [s].
        max_step_s: Largest step [s].
    """

    rtol: float = 1e-6
    atol: float = 1e-8
    initial_step_s: float = 0.005
    min_step_s: float = 1e-7
    max_step_s: float = 0.05

    def __post_init__(self) -> None:
        for name in ("rtol", "atol", "initial_step_s", "min_step_s", "max_step_s"):
            value = getattr(self, name)
            if not (0.0 < value < 1.0):
                raise ParameterError(name, value, "0 < value < 1", "CashKarp45")

    def advance(
        self,
        rmp: RmpModel,
        accel: AccelerationFunction,
        t: float,
        q: NDArray[np.float64],
        v: NDArray[np.float64],
        duration: float,
        first_acceleration: NDArray[np.float64] | None = None,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Integrate with adaptive steps, landing exactly on ``t + duration``."""
        t_end = t + duration
        h = min(self.initial_step_s, duration)
        a1 = first_acceleration
        while t < t_end - 1e-12:
            h = min(h, t_end - t)
            q_new, v_new, error = _rkmk_step(rmp, _CASH_KARP, accel, t, q, v, h, a1)
            if error is None:  # pragma: no cover - the tableau is embedded
                raise SimulationError("CashKarp45 needs an embedded tableau")
            size = np.concatenate([np.abs(q[:3]), np.ones(3), np.abs(q[7:]), np.abs(v)])
            err = float(np.max(np.abs(error) / (self.atol + self.rtol * size)))
            if err <= 1.0 or h <= self.min_step_s:
                if err > 1.0:
                    raise SimulationError(
                        f"CashKarp45: step {h:g} s at t = {t:.6f} s is "
                        "below min_step_s and still too inaccurate"
                    )
                t += h
                q, v = q_new, v_new
                a1 = None
                grow = 5.0 if err < 1.89e-4 else 0.9 * err**-0.2
                h = min(h * grow, self.max_step_s)
            else:
                h = max(h * max(0.9 * err**-0.25, 0.1), self.min_step_s)
        return q, v

    def describe(self) -> dict[str, object]:
        """Type and tolerances."""
        return {
            "type": "CashKarp45",
            "rtol": self.rtol,
            "atol": self.atol,
            "max_step_s": self.max_step_s,
        }
