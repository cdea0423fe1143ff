import math

import numpy as np
import pytest

from rmp_pin.constants import STANDARD_GRAVITY_MPS2 as G
from rmp_pin.exceptions import ParameterError
from rmp_pin.seakeeping.hull_parameters import HullParameters
from rmp_pin.seakeeping.ship_response import ShipResponse, encounter_frequency, length_slope

SURGE, SWAY, HEAVE, ROLL, PITCH, YAW = range(6)
HULL = HullParameters(
    length_m=68.0, beam_m=12.8, draught_m=4.6, block_coefficient=0.53, metacentric_height_m=1.0
)
RESPONSE = ShipResponse(HULL)
HEADINGS_DEG = [180.0, 150.0, 135.0, 100.0, 60.0, 20.0, 0.0]
SPEEDS = [0.0, 2.5, 7.0]


def printed_jmo(omega, beta, speed, hull):
    """The heave and pitch moduli exactly as printed (Jensen, Mansour & Olsen 2004)."""
    L, B0, T, CB = hull.length_m, hull.beam_m, hull.draught_m, hull.block_coefficient
    B = CB * B0
    k = omega**2 / G
    Fn = speed / math.sqrt(G * L)
    alpha = 1 - Fn * np.sqrt(k * L) * np.cos(beta)
    omega_e = omega - omega**2 * speed * np.cos(beta) / G
    A = 2 * np.sin(omega_e**2 * B / (2 * G)) * np.exp(-(omega_e**2) * T / G)
    ke = np.abs(k * np.cos(beta))
    f = np.sqrt((1 - k * T) ** 2 + (A**2 / (k * B * alpha**3)) ** 2)
    kappa = np.exp(-k * T)
    F = kappa * f * (2 / (ke * L)) * np.sin(ke * L / 2)
    Gp = (
        kappa
        * f
        * (24 / ((ke * L) ** 2 * L))
        * (np.sin(ke * L / 2) - (ke * L / 2) * np.cos(ke * L / 2))
    )
    eta = 1 / np.sqrt((1 - 2 * k * T * alpha**2) ** 2 + (A**2 / (k * B * alpha**2)) ** 2)
    return eta * np.abs(F), eta * np.abs(Gp)


@pytest.mark.parametrize("speed", SPEEDS)
@pytest.mark.parametrize("heading_deg", HEADINGS_DEG)
def test_heave_rao_tends_to_one_for_long_waves(heading_deg, speed):
    omega = np.array([0.2, 0.1, 0.05, 0.02])
    heave = RESPONSE.rao(omega, math.radians(heading_deg), speed)[:, HEAVE]
    error = np.abs(heave - 1.0)
    assert error[-1] < 1e-4
    assert np.all(np.diff(error) < 0.0)  # converges as the waves lengthen


@pytest.mark.parametrize("speed", SPEEDS)
@pytest.mark.parametrize("heading_deg", [180.0, 150.0, 135.0, 60.0, 20.0, 0.0])
def test_pitch_rao_tends_to_wave_slope_for_long_waves(heading_deg, speed):
    # Pitch (bow down positive) follows θ = −∂ζ/∂x: complex i k cos β, modulus k|cos β|.
    beta = math.radians(heading_deg)
    omega = np.array([0.2, 0.1, 0.05, 0.02])
    slope = 1j * omega**2 / G * math.cos(beta)
    ratio = RESPONSE.rao(omega, beta, speed)[:, PITCH] / slope
    error = np.abs(ratio - 1.0)
    assert error[-1] < 1e-4
    assert np.all(np.diff(error) < 0.0)


@pytest.mark.parametrize("speed", SPEEDS)
@pytest.mark.parametrize("heading_deg", [170.0, 135.0, 110.0, 70.0, 30.0, 5.0])
def test_heave_and_pitch_moduli_match_the_printed_formulas(heading_deg, speed):
    # Covers following seas with ω_e < 0 (ω > g / (U cos β)) as well.
    beta = math.radians(heading_deg)
    omega = np.linspace(0.15, 3.0, 300)
    rao = RESPONSE.rao(omega, beta, speed)
    heave, pitch = printed_jmo(omega, beta, speed, HULL)
    np.testing.assert_allclose(np.abs(rao[:, HEAVE]), heave, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(np.abs(rao[:, PITCH]), pitch, rtol=1e-9, atol=1e-12)


def test_responses_are_continuous_through_beam_seas_and_zero_encounter_frequency():
    # The printed forms are 0/0 at k_e = 0 (β = 90°) and at ω_e = 0 (following sea).
    near = RESPONSE.rao(0.6, math.radians(90.0 + 1e-6), 0.0)
    at = RESPONSE.rao(0.6, math.radians(90.0), 0.0)
    np.testing.assert_allclose(at, near, atol=1e-7)
    speed = 5.0
    omega_zero = G / speed  # ω_e = 0 in a following sea (β = 0)
    values = RESPONSE.rao(omega_zero * np.array([1 - 1e-7, 1.0, 1 + 1e-7]), 0.0, speed)
    assert np.all(np.isfinite(values))
    np.testing.assert_allclose(values[1], values[0], atol=1e-6)
    np.testing.assert_allclose(values[1], values[2], atol=1e-6)


def test_roll_rao_peaks_at_roll_natural_period():
    omega = np.linspace(0.3, 1.2, 90_001)
    roll = RESPONSE.rao(omega, math.pi / 2, 0.0)[:, ROLL]
    peak_period = 2 * math.pi / omega[np.argmax(np.abs(roll))]
    assert peak_period == pytest.approx(HULL.roll_natural_period_s, rel=0.02)
    # Divided by the effective slope, what is left is the 1-DOF oscillator, whose
    # amplification peaks exactly at ω_φ √(1 − 2ζ²).
    k = omega**2 / G
    amplification = np.abs(roll / (k * np.exp(-k * HULL.draught_m)))
    zeta = HULL.roll_damping_ratio
    assert omega[np.argmax(amplification)] == pytest.approx(
        HULL.roll_natural_frequency_radps * math.sqrt(1 - 2 * zeta**2), abs=2e-5
    )
    assert amplification.max() == pytest.approx(1 / (2 * zeta * math.sqrt(1 - zeta**2)), rel=1e-6)


def test_roll_rao_peaks_at_roll_natural_period_in_encounter_frequency():
    speed, beta = 4.0, math.radians(120.0)
    omega = np.linspace(0.2, 1.0, 80_001)
    roll = RESPONSE.rao(omega, beta, speed)[:, ROLL]
    omega_e = encounter_frequency(omega[np.argmax(np.abs(roll))], beta, speed)
    assert 2 * math.pi / omega_e == pytest.approx(HULL.roll_natural_period_s, rel=0.03)


@pytest.mark.parametrize("heading_deg", [150.0, 90.0, 45.0])
def test_roll_rao_tends_to_wave_slope_for_long_waves(heading_deg):
    # Roll (starboard down positive) follows φ = ∂ζ/∂y: complex −i k sin β.
    beta = math.radians(heading_deg)
    omega = np.array([0.1, 0.01, 0.001])
    ratio = RESPONSE.rao(omega, beta, 3.0)[:, ROLL] / (-1j * omega**2 / G * math.sin(beta))
    # The damping term 2ζω_e/ω_φ makes the convergence linear in ω.
    error = np.abs(ratio - 1.0)
    assert error[-1] < 1e-3
    assert np.all(np.diff(error) < 0.0)


@pytest.mark.parametrize("heading_deg", [150.0, 90.0, 30.0])
def test_horizontal_motions_follow_the_orbital_displacement_for_long_waves(heading_deg):
    beta = math.radians(heading_deg)
    rao = RESPONSE.rao(0.01, beta, 2.0)
    assert rao[SURGE] == pytest.approx(-1j * math.cos(beta), abs=1e-4)
    assert rao[SWAY] == pytest.approx(-1j * math.sin(beta), abs=1e-4)
    k = 0.01**2 / G
    assert rao[YAW] / k == pytest.approx(-math.sin(beta) * math.cos(beta), abs=1e-3)


@pytest.mark.parametrize("omega", [0.3, 0.7, 1.5])
def test_yaw_is_least_squares_slope_of_sway_along_the_hull(omega):
    beta = math.radians(125.0)
    k = omega**2 / G
    x = np.linspace(-HULL.length_m / 2, HULL.length_m / 2, 20_001)
    sway_along = (
        -1j * math.sin(beta) * math.exp(-k * HULL.draught_m) * np.exp(-1j * k * math.cos(beta) * x)
    )
    slope = np.trapezoid(x * sway_along, x) / np.trapezoid(x**2, x)
    assert RESPONSE.rao(omega, beta, 0.0)[YAW] == pytest.approx(slope, rel=1e-6)


def test_length_slope_series_meets_exact_form():
    q = np.array([0.999e-3, 1.001e-3]) * 2 / HULL.length_m
    values = length_slope(q, HULL.length_m)
    assert values[0] == pytest.approx(values[1] * 0.999 / 1.001, rel=1e-9)


def test_head_seas_excite_no_roll_sway_or_yaw():
    rao = RESPONSE.rao(np.linspace(0.2, 2.0, 50), math.pi, 5.0)
    assert np.max(np.abs(rao[:, [SWAY, ROLL, YAW]])) < 1e-12


def test_encounter_frequency_rises_in_head_seas_and_falls_in_following_seas():
    omega = np.array([0.5, 1.0])
    assert np.all(encounter_frequency(omega, math.pi, 5.0) > omega)
    assert np.all(encounter_frequency(omega, 0.0, 5.0) < omega)
    assert encounter_frequency(1.0, math.pi, 5.0) == pytest.approx(1.0 + 5.0 / G)


def test_roll_natural_period_from_gm_and_gyration_radius():
    assert HULL.roll_gyration_radius_m == pytest.approx(0.4 * 12.8)
    assert HULL.roll_natural_period_s == pytest.approx(2 * math.pi * 5.12 / math.sqrt(G * 1.0))


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("block_coefficient", 0.0),
        ("block_coefficient", 1.2),
        ("metacentric_height_m", -0.1),
        ("draught_m", 0.0),
        ("roll_damping_ratio", 0.0),
        ("roll_gyration_radius_m", -1.0),
    ],
)
def test_hull_parameters_reject_out_of_range_values(field, value):
    kwargs = {
        "length_m": 68.0,
        "beam_m": 12.8,
        "draught_m": 4.6,
        "block_coefficient": 0.53,
        "metacentric_height_m": 1.0,
        field: value,
    }
    with pytest.raises(ParameterError) as error:
        HullParameters(**kwargs)
    assert error.value.field == field


def test_rao_rejects_non_positive_frequency_and_negative_speed():
    with pytest.raises(ParameterError):
        RESPONSE.rao([0.0, 1.0], math.pi)
    with pytest.raises(ParameterError):
        RESPONSE.rao(1.0, math.pi, -1.0)
