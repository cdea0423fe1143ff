"""Apparent gravity and the capture point on a moving deck, against direct computations."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rmp_pin.balance import apparent_gravity_in_foot, capture_point, com_in_foot
from rmp_pin.constants import STANDARD_GRAVITY_MPS2
from rmp_pin.controller import Observation
from rmp_pin.motion.deck_motion import DeckMotion, DeckState
from rmp_pin.motion.ship_motion import RegularWaveShipMotion
from rmp_pin.person.model import V_ANKLE, RmpModel
from rmp_pin.person.parameters import RmpParameters

G = STANDARD_GRAVITY_MPS2  # the model's default gravity


def rot_x(angle_rad: float) -> np.ndarray:
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def deck_state(rotation=None, velocity=None, acceleration=None) -> DeckState:
    """A foot frame at the world origin with the given rotation, twist and its derivative."""
    return DeckState(
        0.0,
        np.zeros(3),
        np.eye(3) if rotation is None else np.asarray(rotation, float),
        np.zeros(6) if velocity is None else np.asarray(velocity, float),
        np.zeros(6) if acceleration is None else np.asarray(acceleration, float),
    )


def gravity_of(state: DeckState, g: float = G) -> np.ndarray:
    return apparent_gravity_in_foot(
        state.rotation_foot_to_world, state.velocity_foot_local, state.acceleration_foot_local, g
    )


def test_a_still_deck_rolled_by_phi_feels_g_cos_phi_along_its_normal_and_g_sin_phi_sideways():
    # Rx(φ)ᵀ (0, 0, −g) = (0, −g sin φ, −g cos φ): the foot's left (y) axis rises with φ.
    phi = 0.1
    np.testing.assert_allclose(
        gravity_of(deck_state(rot_x(phi))),
        [0.0, -G * 0.0998334, -G * 0.9950042],
        rtol=1e-6,
    )


def test_a_level_deck_accelerating_upward_at_2_mps2_adds_2_mps2_to_the_apparent_gravity():
    np.testing.assert_allclose(
        gravity_of(deck_state(acceleration=[0.0, 0.0, 2.0, 0.0, 0.0, 0.0])), [0.0, 0.0, -(G + 2.0)]
    )


def test_a_deck_turning_at_a_constant_rate_adds_the_centripetal_acceleration():
    # The foot moves forward at 1 m/s while yawing at 0.5 rad/s: a circle of radius 2 m, on
    # which the classical acceleration is v²/r = 0.5 m/s² toward the centre (to the left,
    # +y), though the spatial acceleration (the derivative of the local twist) is zero.
    turning = deck_state(velocity=[1.0, 0.0, 0.0, 0.0, 0.0, 0.5])
    np.testing.assert_allclose(gravity_of(turning), [0.0, -0.5, -G], atol=1e-15)


def test_apparent_gravity_on_a_moving_deck_is_rotated_gravity_minus_the_foot_acceleration():
    # A second way: the foot's classical acceleration by central differences of its world
    # position (h = 1 ms: truncation ~h² a ω² / 12 < 1e-7 m/s² for the ~7-s deck periods).
    deck = DeckMotion.from_stance_deg(RegularWaveShipMotion(), 45.0, (-5.0, 3.0, 2.5))
    h = 1e-3
    for t in (1.3, 3.7, 11.0):
        before, now, after = (deck.state(t + dt) for dt in (-h, 0.0, h))
        acceleration_in_world = (
            after.position_foot_in_world
            - 2.0 * now.position_foot_in_world
            + before.position_foot_in_world
        ) / h**2
        expected = now.rotation_foot_to_world.T @ (
            np.array([0.0, 0.0, -G]) - acceleration_in_world
        )
        np.testing.assert_allclose(gravity_of(now), expected, atol=1e-5)


def test_the_capture_point_is_the_com_plus_its_velocity_over_omega_by_hand():
    # ω = √(g_n / h) = √(11.81 / 0.9) = 3.62246 1/s; ξ = c + ċ / ω.
    icp = capture_point(np.array([0.02, -0.01, 0.9]), np.array([0.3, 0.1, 0.0]), 11.81)
    np.testing.assert_allclose(icp, [0.02 + 0.3 / 3.62246, -0.01 + 0.1 / 3.62246], atol=1e-6)


def test_the_capture_point_on_a_tilted_accelerating_deck_uses_the_deck_normal_gravity():
    # Rolled by 0.1 rad and accelerating upward at 2 m/s² (foot frame): g_n = g cos 0.1 + 2.
    # Leaning forward at 0.2 rad/s about the ankle, the COM (on the leg, 0.87 m above the
    # ankle at the sole) moves forward at 0.87 · 0.2 m/s.
    rmp = RmpModel()
    v = np.zeros(9)
    v[V_ANKLE] = (0.0, 0.2)
    state = deck_state(rot_x(0.1), acceleration=[0.0, 0.0, 2.0, 0.0, 0.0, 0.0])
    observation = Observation.of_state(rmp, state, rmp.neutral_person_configuration(), v)
    g_n = G * math.cos(0.1) + 2.0
    assert observation.gravity_normal_mps2 == pytest.approx(g_n)
    omega = math.sqrt(g_n / 0.87)
    np.testing.assert_allclose(observation.capture_point_in_foot, [0.87 * 0.2 / omega, 0.0])


def test_the_com_height_of_the_capture_point_is_measured_from_the_sole_not_the_ankle():
    rmp = RmpModel(RmpParameters(ankle_height_m=0.08))
    v = np.zeros(9)
    v[V_ANKLE] = (0.0, 0.2)
    com = com_in_foot(rmp, rmp.neutral_person_configuration(), v)
    # The COM is 0.79 m above the ankle, so it moves at 0.79 · 0.2 m/s; h is still 0.87 m.
    np.testing.assert_allclose(com.velocity_com_in_foot, [0.79 * 0.2, 0.0, 0.0], atol=1e-12)
    state = deck_state()
    observation = Observation.of_state(rmp, state, rmp.neutral_person_configuration(), v)
    np.testing.assert_allclose(
        observation.capture_point_in_foot, [0.79 * 0.2 * math.sqrt(0.87 / G), 0.0], atol=1e-12
    )
