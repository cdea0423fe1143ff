"""Graham's rigid block: hand-computed cases, its linearised form, and Rice's rate."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from rmp_pin.constants import STANDARD_GRAVITY_MPS2
from rmp_pin.exceptions import ParameterError
from rmp_pin.graham.graham_block import GrahamBlock
from rmp_pin.graham.upcrossing import rice_upcrossing_rate, upcrossing_times
from rmp_pin.mii import EVENT_COLUMNS
from rmp_pin.motion.deck_motion import DeckMotion
from rmp_pin.motion.ship_motion import (
    QuadraticShipMotion,
    RegularWaveShipMotion,
    ShipDisplacements,
    ShipMotion,
)
from rmp_pin.person.parameters import RmpParameters

G = STANDARD_GRAVITY_MPS2  # the block's default gravity


class SinusoidSumShipMotion(ShipMotion):
    """Sway and roll as sums of cosines ``Σ a_i cos(ω_i t + φ_i)``, exact derivatives."""

    def __init__(
        self,
        omega: np.ndarray,
        sway_m: np.ndarray,
        sway_phase: np.ndarray,
        roll_rad: np.ndarray,
        roll_phase: np.ndarray,
    ) -> None:
        self.components = [(1, omega, sway_m, sway_phase), (3, omega, roll_rad, roll_phase)]

    def displacements(self, time_s: ArrayLike) -> ShipDisplacements:
        t = np.atleast_1d(np.asarray(time_s, dtype=float))
        pos, vel, acc = (np.zeros((t.size, 6)) for _ in range(3))
        for column, omega, amplitude, phase in self.components:
            for w, a, p in zip(omega, amplitude, phase, strict=True):
                arg = w * t + p
                c, s = np.cos(arg), np.sin(arg)
                pos[:, column] += a * c
                vel[:, column] -= a * w * s
                acc[:, column] -= a * w * w * c
        return ShipDisplacements(t, pos, vel, acc)


def _regular_roll(amplitude_rad: float, period_s: float) -> RegularWaveShipMotion:
    return RegularWaveShipMotion(
        amplitude=(0.0, 0.0, 0.0, amplitude_rad, 0.0, 0.0),
        period_s=(1.0, 1.0, 1.0, period_s, 1.0, 1.0),
        phase_rad=(0.0,) * 6,
    )


def test_a_still_deck_gives_zero_estimators_and_no_events():
    block = GrahamBlock()
    deck = DeckMotion(QuadraticShipMotion())
    estimates = block.force_estimates(deck.sample(np.linspace(0.0, 10.0, 11)))
    np.testing.assert_allclose(estimates.lateral, 0.0, atol=1e-15)
    np.testing.assert_allclose(estimates.longitudinal, 0.0, atol=1e-15)
    np.testing.assert_allclose(estimates.sliding, 0.0, atol=1e-15)
    np.testing.assert_allclose(estimates.specific_force_com_in_foot, [[0.0, 0.0, -G]] * 11)
    assert block.events(deck, 10.0).empty


@pytest.mark.parametrize("stance_deg", [0.0, 90.0])
def test_a_statically_heeled_deck_loads_the_low_edge_by_the_tangent_of_the_heel(stance_deg):
    # Roll +10° lowers starboard. Facing the bow (stance 0) starboard is the person's
    # right: LFE = −tan 10°. Facing port (stance 90°) starboard is behind: LoFE = −tan 10°.
    roll = math.radians(10.0)
    deck = DeckMotion.from_stance_deg(
        QuadraticShipMotion(initial_position=(0, 0, 0, roll, 0, 0)), stance_deg, (3.0, -2.0, 5.0)
    )
    estimates = GrahamBlock().force_estimates(deck.sample([0.0]))
    lateral, longitudinal = (
        (estimates.lateral, estimates.longitudinal)
        if stance_deg == 0.0
        else (estimates.longitudinal, -estimates.lateral)
    )
    np.testing.assert_allclose(lateral, -math.tan(roll), rtol=1e-12)
    np.testing.assert_allclose(longitudinal, 0.0, atol=1e-12)
    np.testing.assert_allclose(estimates.sliding, math.tan(roll), rtol=1e-12)


def test_small_roll_matches_grahams_linearised_form_with_the_rotational_inertia_term():
    # Graham's first-order form at a deck point z_d above the roll axis, COM height h:
    # LFE ≈ (−g φ + (z_d + h + h/3) φ̈) / g = −φ (1 + (z_d + 4h/3) ω² / g) for φ = A cos ωt.
    amplitude, period, z_deck = math.radians(0.5), 6.0, 4.0
    block = GrahamBlock()
    deck = DeckMotion(_regular_roll(amplitude, period), (0.0, 0.0, z_deck))
    omega = 2.0 * math.pi / period
    times = np.linspace(0.0, period, 241)
    estimates = block.force_estimates(deck.sample(times))
    phi = amplitude * np.sin(omega * times)
    gain = 1.0 + (z_deck + block.com_height_m * 4.0 / 3.0) * omega**2 / G
    # Second-order terms (tan vs sin, centripetal, cos φ in f_n) are ~φ² ≈ 1e-4 of it.
    np.testing.assert_allclose(estimates.lateral, -gain * phi, atol=2e-4 * gain * amplitude)
    without_inertia = GrahamBlock(gyration_ratio=0.0).force_estimates(deck.sample(times))
    difference = estimates.lateral - without_inertia.lateral
    np.testing.assert_allclose(
        difference, -block.com_height_m / 3.0 * omega**2 * phi / G, atol=1e-6
    )


def test_a_tipping_roll_gives_one_event_per_upcrossing_alternating_left_and_right():
    # LFE amplitude ≈ tan 20° ≈ 0.36 > 1/4: two tipping events per roll period. The period
    # is long (120 s) so that the block is quasi-static: LFE = −tan φ to about 0.03 %.
    block = GrahamBlock()
    deck = DeckMotion(_regular_roll(math.radians(20.0), 120.0))
    events = block.events(deck, 1200.0)
    assert list(events.columns) == [*EVENT_COLUMNS, "cause"]
    assert dict(events.dtypes.astype(str).iloc[:-1]) == EVENT_COLUMNS
    tipping = events[events["cause"] == "tipping"]
    assert len(tipping) == 20
    # sin rises first: the left side goes up and the block tips to the right.
    assert list(tipping["edge"]) == ["right", "left"] * 10
    assert (events["kind"] == "mii").all() and (events["model"] == "graham").all()
    assert events[["icp_x_m", "icp_y_m"]].isna().all().all()
    expected_cop = np.where(tipping["edge"] == "left", 1.0, -1.0) * 0.25 * block.com_height_m
    np.testing.assert_allclose(tipping["cop_y_m"], expected_cop, atol=1e-4)
    # Each crossing of tan φ = 1/4 on φ = A sin(ωt): t = asin(atan(1/4)/A)/ω (+ period k).
    # Crossing of φ = A sin ωt where tan φ + (4h/3) ω² φ / g = 1/4 (the rotational terms
    # of the previous test; the centripetal one is 10× smaller still).
    omega = 2.0 * math.pi / 120.0
    gain = 4.0 * block.com_height_m / 3.0 * omega**2 / G
    phi = brentq(lambda p: math.tan(p) + gain * p - 0.25, 0.0, 0.5)
    first = math.asin(phi / math.radians(20.0)) / omega
    assert tipping["time_s"].iloc[0] == pytest.approx(first, abs=1e-3)
    assert tipping["time_s"].iloc[2] == pytest.approx(first + 120.0, abs=1e-3)


def test_a_sway_beyond_friction_slides_the_block_away_from_the_acceleration():
    # Sway acceleration ±0.8 g: f_y = −ÿ, so SFE = 0.8 |cos| crosses μ = 0.7 twice a period.
    period = 10.0
    amplitude = 0.8 * G / (2.0 * math.pi / period) ** 2
    motion = RegularWaveShipMotion(
        amplitude=(0.0, amplitude, 0.0, 0.0, 0.0, 0.0),
        period_s=(1.0, period, 1.0, 1.0, 1.0, 1.0),
        phase_rad=(0.0, -math.pi / 2.0, 0.0, 0.0, 0.0, 0.0),
    )
    block = GrahamBlock(lateral_tipping_coefficient=5.0)  # isolate sliding
    events = block.events(DeckMotion(motion), 100.0)
    assert set(events["cause"]) == {"sliding"}
    assert len(events) == 20
    # y = −A cos ωt: ÿ = +0.8 g cos ωt, largest at t = 0 (not a crossing: starts above);
    # the first crossing is on the way to ÿ = −0.8 g at t = 5 s, f_y > 0: slides left.
    assert events["edge"].iloc[0] == "left"
    assert list(events["edge"]) == ["left", "right"] * 10


def test_a_stationary_sea_counts_as_many_tippings_as_rices_rate_predicts():
    # A synthetic stationary sea: sway and roll, 400 random-phase components of a smooth
    # spectrum on the harmonics of the record length T (so the record is one period of the
    # process and its mean square is exactly m0). Roll is kept to about 2° so that the
    # estimator is linear, hence Gaussian, to about 0.1 %.
    duration, z_deck, level = 20_000.0, 3.0, 0.25
    block = GrahamBlock()
    h = block.com_height_m
    omega = 2.0 * math.pi / duration * np.arange(1115, 3820, 7)  # 0.35–1.2 rad/s
    d_omega = 2.0 * math.pi / duration * 7
    shape = np.exp(-0.5 * ((omega - 0.7) / 0.15) ** 2)
    rng = np.random.default_rng(20)
    sway_phase, roll_phase = rng.uniform(0.0, 2.0 * math.pi, (2, omega.size))
    sway_acc = np.sqrt(2.0 * shape * d_omega)  # amplitudes of −ÿ before scaling
    roll = math.radians(2.0) * np.sqrt(2.0 * shape * d_omega / np.sum(shape * d_omega))
    # Linearised (previous test, plus sway): LFE = −ÿ/g − (1 + (z + 4h/3) ω²/g) φ.
    roll_part = -(1.0 + (z_deck + 4.0 * h / 3.0) * omega**2 / G) * roll * np.exp(1j * roll_phase)
    # Scale the sway so that the estimator's standard deviation is level / 1.25.
    sway_unit = sway_acc / G * np.exp(1j * sway_phase)
    target_m0 = (level / 1.25) ** 2
    scale = _scale_for_variance(sway_unit, roll_part, target_m0)
    c = scale * sway_unit + roll_part
    m0, m2 = float(np.sum(np.abs(c) ** 2) / 2), float(np.sum((omega * np.abs(c)) ** 2) / 2)
    motion = SinusoidSumShipMotion(
        omega, scale * sway_acc / omega**2, sway_phase, roll, roll_phase
    )
    times = np.arange(0.0, duration, 0.2)
    estimates = block.force_estimates(DeckMotion(motion, (0.0, 0.0, z_deck)).sample(times))
    # The transfer function is right: the record's mean square is m0 (to the O(φ²) terms).
    assert np.mean(estimates.lateral**2) == pytest.approx(m0, rel=0.01)
    counted = len(upcrossing_times(times, estimates.lateral, level)) + len(
        upcrossing_times(times, -estimates.lateral, level)
    )
    expected = 2.0 * rice_upcrossing_rate(m0, m2, level) * duration
    # Counting statistics: the crossings of a level 1.25 σ of a broad-band process are
    # close to a Poisson stream, standard deviation √expected (here ≈ 2.2 % of ~2000);
    # three of them.
    assert abs(counted - expected) < 3.0 * math.sqrt(expected), (counted, expected)
    events = block.events_from_estimates(estimates)
    assert (events["cause"] == "tipping").sum() == counted


def _scale_for_variance(sway_unit: np.ndarray, roll_part: np.ndarray, m0: float) -> float:
    # Solve Σ|s·u + r|²/2 = m0 for s > 0 (a quadratic in s).
    a = np.sum(np.abs(sway_unit) ** 2) / 2
    b = np.sum(np.real(sway_unit * np.conj(roll_part)))
    c = np.sum(np.abs(roll_part) ** 2) / 2 - m0
    return float((-b + math.sqrt(b * b - 4 * a * c)) / (2 * a))


def test_the_persons_block_tips_at_half_width_and_half_foot_length_over_com_height():
    parameters = RmpParameters()
    block = GrahamBlock.from_parameters(parameters)
    assert block.lateral_tipping_coefficient == pytest.approx(0.20 / 0.87)
    assert block.longitudinal_tipping_coefficient == pytest.approx(0.13 / 0.87)


def test_rice_rate_of_the_mean_level_is_the_zero_crossing_frequency():
    # ν⁺(0) = (1/2π) √(m2/m0): a sinusoid-like narrow band at 1 rad/s crosses zero once
    # every 2π s.
    assert rice_upcrossing_rate(2.0, 2.0, 0.0) == pytest.approx(1.0 / (2.0 * math.pi))
    assert rice_upcrossing_rate(1.0, 1.0, 2.0) == pytest.approx(math.exp(-2.0) / (2 * math.pi))


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("friction_coefficient", -0.1),
        ("com_height_m", 0.0),
        ("lateral_tipping_coefficient", float("nan")),
        ("gyration_ratio", -1.0),
    ],
)
def test_a_block_with_an_impossible_parameter_is_refused_naming_the_field(field, value):
    with pytest.raises(ParameterError) as error:
        GrahamBlock(**{field: value})
    assert error.value.field == field and error.value.owner == "GrahamBlock"
