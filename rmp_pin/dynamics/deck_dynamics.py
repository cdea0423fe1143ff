"""Exact dynamics of the person on a deck whose 6-DOF motion is prescribed.

With the deck's free-flyer root (index ``b``, 6 DOF) and the person's joints (``p``,
9 DOF), the Newton–Euler equations of the whole tree are (thesis eq. (3.47), with the
deck's motion folded in exactly rather than into gravity alone):

    [ M_bb  M_bp ] [ a_b ]   [ h_b ]   [ f_b ]
    [ M_pb  M_pp ] [ a_p ] + [ h_p ] = [ τ   ]

``a_b`` (the deck's spatial acceleration in the foot frame) is given, so the person's
accelerations are the partitioned solve (thesis eq. (3.48))

    a_p = M_pp⁻¹ (τ − RNEA(q, v, [a_b, 0])_p)

and the wrench the deck exerts on the foot, in the foot frame at the foot origin, is the
deck row of the inverse dynamics: ``f_b = RNEA(q, v, [a_b, 0])_b + M_bp a_p``. The
velocity-product terms of the deck's rotation (Coriolis, centrifugal) come from RNEA with
the deck's full velocity, so nothing is approximated. CRBA and RNEA both accept mimic
joints; ABA does not, hence this partitioned form.

Pinocchio's spatial vectors are ``[linear, angular]``; so is ``wrench_deck_on_foot``:
``[force (3), torque about the foot origin (3)]`` in foot-frame components.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from scipy.linalg.lapack import dposv

from rmp_pin.exceptions import SimulationError
from rmp_pin.motion.deck_motion import DeckState
from rmp_pin.person.model import NQ_DECK, NV_DECK, RmpModel


@dataclass(frozen=True)
class DynamicsResult:
    """Output of :func:`forward_dynamics`.

    Attributes:
        acceleration: Person's joint accelerations ``a_p`` (9,) [m/s², rad/s²].
        wrench_deck_on_foot: ``[force, torque]`` the deck exerts on the foot, foot frame,
            about the foot origin [N, N·m], shape (6,).
    """

    acceleration: NDArray[np.float64]
    wrench_deck_on_foot: NDArray[np.float64]


def full_state(
    deck: DeckState, q_person: NDArray[np.float64], v_person: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``(q, v)`` of the whole Pinocchio model from the deck's and the person's states."""
    return (
        np.concatenate([deck.configuration(), q_person]),
        np.concatenate([deck.velocity_foot_local, v_person]),
    )


def _solve(
    rmp: RmpModel,
    q: NDArray[np.float64],
    v: NDArray[np.float64],
    acceleration_deck: NDArray[np.float64],
    tau: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """``(a_p, bias, mass)``: the partitioned solve and the terms the wrench needs."""
    model, data = rmp.model, rmp.data
    a = rmp.acceleration_buffer
    a[:NV_DECK] = acceleration_deck
    bias = pin.rnea(model, data, q, v, a)
    mass = pin.crba(model, data, q)
    # Cholesky solve straight through LAPACK: numpy.linalg.solve's checks cost 3× the solve.
    _, a_p, info = dposv(mass[NV_DECK:, NV_DECK:], tau - bias[NV_DECK:])
    if info != 0:  # pragma: no cover - guarded by RmpParameters (hip rotor inertia > 0)
        raise SimulationError(
            f"the person's mass matrix is not positive definite (LAPACK "
            f"dposv info = {info}) at q = {q[NQ_DECK:]}"
        )
    return a_p, bias, mass


def person_acceleration_full(
    rmp: RmpModel,
    q: NDArray[np.float64],
    v: NDArray[np.float64],
    acceleration_deck: NDArray[np.float64],
    tau: NDArray[np.float64],
) -> NDArray[np.float64]:
    """The person's accelerations alone, as in :func:`forward_dynamics_full`.

    The integrator's hot path: the foot wrench is not formed.
    """
    return _solve(rmp, q, v, acceleration_deck, tau)[0]


def forward_dynamics_full(
    rmp: RmpModel,
    q: NDArray[np.float64],
    v: NDArray[np.float64],
    acceleration_deck: NDArray[np.float64],
    tau: NDArray[np.float64],
) -> DynamicsResult:
    """:func:`forward_dynamics` on full ``q`` (17) and ``v`` (15) vectors.

    Args:
        rmp: The model (its ``data`` is overwritten).
        q: Full configuration, deck first.
        v: Full velocity, deck first.
        acceleration_deck: Deck spatial acceleration in the foot frame (6,).
        tau: Person's joint torques/forces (9,) [N·m, N].
    """
    a_p, bias, mass = _solve(rmp, q, v, acceleration_deck, tau)
    wrench = bias[:NV_DECK] + mass[:NV_DECK, NV_DECK:] @ a_p
    return DynamicsResult(a_p, wrench)


def forward_dynamics(
    rmp: RmpModel,
    q_person: NDArray[np.float64],
    v_person: NDArray[np.float64],
    tau: NDArray[np.float64],
    deck: DeckState,
) -> DynamicsResult:
    """Joint accelerations and deck-on-foot wrench for a prescribed deck motion.

    Thesis eqs. (3.47)–(3.48), solved exactly for a 6-DOF deck (see module docstring).

    Args:
        rmp: The model (its ``data`` is overwritten).
        q_person: Person's configuration (10,).
        v_person: Person's velocity (9,).
        tau: Joint torques and forces (9,): ankle roll, pitch [N·m]; leg [N]; hip about
            the trunk's x, y, z [N·m]; mass pairs [N] (force on the primary mass; the
            mirror joint is driven through the mimic constraint).
        deck: The deck's state at this time.

    Returns:
        The accelerations and the foot wrench.
    """
    q, v = full_state(deck, q_person, v_person)
    return forward_dynamics_full(rmp, q, v, deck.acceleration_foot_local, tau)


def inverse_dynamics(
    rmp: RmpModel,
    q_person: NDArray[np.float64],
    v_person: NDArray[np.float64],
    a_person: NDArray[np.float64],
    deck: DeckState,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Torques that produce ``a_person`` on the moving deck, and the foot wrench.

    Returns:
        ``(tau (9,), wrench_deck_on_foot (6,))``.
    """
    q, v = full_state(deck, q_person, v_person)
    a = np.concatenate([deck.acceleration_foot_local, a_person])
    out = pin.rnea(rmp.model, rmp.data, q, v, a)
    return out[NV_DECK:].copy(), out[:NV_DECK].copy()
