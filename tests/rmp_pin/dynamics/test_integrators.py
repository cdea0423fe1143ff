"""RKMK integration on the person's configuration manifold: order, tolerance, unit quaternion."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from rmp_pin.dynamics.deck_dynamics import forward_dynamics
from rmp_pin.dynamics.integrators import CashKarp45, Integrator, Rk4
from rmp_pin.person.model import Q_HIP, V_HIP, V_LEG, RmpModel
from rmp_pin.person.parameters import RmpParameters

SWING_S = 0.3  # a zero-torque fall from the tilted posture, short enough to stay smooth


def swing(
    rmp,
    deck,
    integrator: Integrator,
    state,
    duration_s: float = SWING_S,
    tau: np.ndarray | None = None,
) -> np.ndarray:
    """``[q, v]`` after integrating with constant torques (zero by default)."""
    tau = np.zeros(9) if tau is None else tau

    def accel(t, q, v):
        return forward_dynamics(rmp, q, v, tau, deck).acceleration

    q, v = integrator.advance(rmp, accel, 0.0, np.array(state[0]), np.array(state[1]), duration_s)
    return np.concatenate([q, v])


def test_rk4_error_falls_sixteenfold_when_the_step_is_halved(rmp, still_deck, tilted_state):
    # Richardson: with x_h = x + C h⁴ + O(h⁵), (x_h − x_{h/2}) / (x_{h/2} − x_{h/4}) → 16.
    deck = still_deck.state(0.0)
    x = [swing(rmp, deck, Rk4(step_s=SWING_S / n), tilted_state) for n in (64, 128, 256)]
    ratio = np.linalg.norm(x[0] - x[1]) / np.linalg.norm(x[1] - x[2])
    assert ratio == pytest.approx(16.0, rel=0.05)


@pytest.fixture(scope="module")
def reference_swing(still_deck, tilted_state) -> np.ndarray:
    # RK4 at 0.3/4096 s: its error, from the convergence above, is ~1e-12.
    return swing(RmpModel(), still_deck.state(0.0), Rk4(step_s=SWING_S / 4096), tilted_state)


@pytest.mark.parametrize("tolerance", [1e-6, 1e-8])
def test_cash_karp_meets_its_tolerance_on_a_swing(
    rmp, still_deck, tilted_state, reference_swing, tolerance
):
    integrator = CashKarp45(rtol=tolerance, atol=tolerance)
    x = swing(rmp, still_deck.state(0.0), integrator, tilted_state)
    # Components compared as the step control weighs them: atol + rtol |x|. Global error
    # accumulates over steps, so allow a small factor over the per-step tolerance.
    scaled_error = np.abs(x - reference_swing) / (tolerance + tolerance * np.abs(reference_swing))
    assert np.max(scaled_error) < 5.0
    # And it does take the tolerance seriously: the error is not far below it either.
    assert np.max(scaled_error) > 1e-3


def test_a_tighter_cash_karp_tolerance_gives_a_smaller_error(
    rmp, still_deck, tilted_state, reference_swing
):
    deck = still_deck.state(0.0)
    errors = [
        np.max(
            np.abs(
                swing(rmp, deck, CashKarp45(rtol=tol, atol=tol), tilted_state) - reference_swing
            )
        )
        for tol in (1e-5, 1e-7, 1e-9)
    ]
    assert errors[0] > 10.0 * errors[1] > 100.0 * errors[2]


@pytest.mark.parametrize("integrator", [Rk4(step_s=0.002), CashKarp45()], ids=["rk4", "ck45"])
def test_integration_keeps_the_hip_quaternion_unit(rmp, still_deck, tilted_state, integrator):
    q, v = np.array(tilted_state[0]), np.array(tilted_state[1])
    v[V_HIP] = (6.0, -4.0, 8.0)  # a fast tumble of the trunk
    deck = still_deck.state(0.0)
    for _ in range(20):
        x = swing(rmp, deck, integrator, (q, v), duration_s=0.015)
        q, v = x[:10], x[10:]
        assert np.linalg.norm(q[Q_HIP]) == pytest.approx(1.0, abs=1e-13)


@pytest.mark.parametrize("integrator", [Rk4(step_s=0.01), CashKarp45()], ids=["rk4", "ck45"])
def test_a_free_hip_rotor_spinning_at_constant_rate_is_integrated_exactly(still_deck, integrator):
    # IP configuration: every mass at the hip, so turning the trunk moves no mass and its
    # only inertia is the rotor's, on the hip's relative coordinates. With no hip torque the
    # relative rate ω stays constant and q_hip(t) = q_hip(0) ⊗ exp(ω t), which RKMK
    # reproduces to rounding at any step size.
    rmp = RmpModel(RmpParameters().inverted_pendulum())
    p = rmp.parameters
    q = rmp.neutral_person_configuration()
    q0_hip = Rotation.from_rotvec([0.4, -0.1, 0.7])
    q[Q_HIP] = q0_hip.as_quat()
    omega = np.array([2.0, -3.0, 5.0])
    v = np.zeros(9)
    v[V_HIP] = omega
    tau = np.zeros(9)
    tau[V_LEG] = p.total_mass_kg * p.gravity_mps2  # the leg stays put
    x = swing(rmp, still_deck.state(0.0), integrator, (q, v), duration_s=1.0, tau=tau)
    expected = (q0_hip * Rotation.from_rotvec(omega * 1.0)).as_quat()
    if expected[3] * x[Q_HIP][3] < 0.0:
        expected = -expected
    np.testing.assert_allclose(x[Q_HIP], expected, atol=1e-12)
    np.testing.assert_allclose(x[10:][V_HIP], omega, atol=1e-12)


def test_rk4_covers_a_duration_with_equal_steps_no_longer_than_its_step():
    integrator = Rk4(step_s=0.004)
    assert integrator.steps_for(0.01) == 3
    assert integrator.steps_for(0.008) == 2
    assert integrator.steps_for(1e-5) == 1
