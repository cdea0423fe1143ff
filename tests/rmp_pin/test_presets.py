import math
import subprocess
import sys

import numpy as np
import pytest

from rmp_pin.exceptions import ParameterError
from rmp_pin.motion.deck_motion import DeckMotion
from rmp_pin.motion.sea_state_ship_motion import SeaStateShipMotion
from rmp_pin.presets import (
    DEFAULT_DURATION_S,
    LAB_DECK_POINT_IN_SHIP_M,
    default_sea_deck_motion,
    default_sea_ship_motion,
    research_vessel_hull,
    trial_sea_state,
)


def test_preset_hull_has_the_documented_dimensions():
    hull = research_vessel_hull()
    assert (hull.length_m, hull.beam_m, hull.draught_m) == (68.0, 12.8, 4.6)
    assert hull.roll_natural_period_s == pytest.approx(10.3, abs=0.05)
    # C_B is consistent with the public displacement of 2,160 t of sea water (1.025 t/m³).
    assert hull.displacement_m3 * 1.025 == pytest.approx(2160.0, rel=0.02)


def test_preset_roll_period_agrees_with_the_imo_weather_criterion_estimate():
    hull = research_vessel_hull()
    c = 0.373 + 0.023 * hull.beam_m / hull.draught_m - 0.043 * hull.length_m / 100.0
    imo_period_s = 2.0 * c * hull.beam_m / math.sqrt(hull.metacentric_height_m)
    assert hull.roll_natural_period_s == pytest.approx(imo_period_s, rel=0.03)


def test_trial_sea_is_a_representative_value_of_the_trial_range():
    sea = trial_sea_state()
    assert 2.0 <= sea.significant_wave_height_m <= 5.0  # Thesis Appendix B.3
    assert sea.peak_enhancement == 1.0  # DNV-RP-C205 for Tp/√Hs ≥ 5
    assert sea.spreading_exponent == 10.0
    assert trial_sea_state(long_crested=True).spreading is None


def test_default_sea_deck_motion_stands_the_person_in_the_lab():
    deck = default_sea_deck_motion(45.0)
    assert isinstance(deck, DeckMotion)
    assert isinstance(deck.ship_motion, SeaStateShipMotion)
    assert deck.deck_point_in_ship_m == LAB_DECK_POINT_IN_SHIP_M
    assert deck.stance_rad == pytest.approx(math.radians(45.0))
    assert deck.ship_motion.duration_s == DEFAULT_DURATION_S


def test_default_sea_gives_back_the_trial_significant_wave_height():
    motion = default_sea_ship_motion(seed=3)
    elevation = motion.wave_elevation(np.arange(0.0, 4 * 3600.0, 0.5))
    assert 4.0 * elevation.std() == pytest.approx(3.0, rel=0.03)


def test_default_sea_moves_the_lab_by_plausible_amounts():
    trajectory = default_sea_deck_motion(90.0).sample(np.arange(0.0, DEFAULT_DURATION_S, 0.05))
    heave_rms = trajectory.position_foot_in_world[:, 2].std()
    roll_rms_deg = math.degrees(
        default_sea_ship_motion().displacements(np.arange(0.0, 300.0, 0.05)).position[:, 3].std()
    )
    lateral_acceleration_rms = trajectory.acceleration_foot_local[:, 1].std()
    assert 0.2 < heave_rms < 1.5  # [m]
    assert 0.5 < roll_rms_deg < 6.0
    assert 0.05 < lateral_acceleration_rms < 1.5  # [m/s²]


def test_options_replace_the_preset_values():
    motion = default_sea_ship_motion(
        sea_state=trial_sea_state(
            significant_wave_height_m=4.5, peak_period_s=11.0, peak_enhancement=2.0
        ),
        hull=research_vessel_hull(length_m=80.0, beam_m=14.0, metacentric_height_m=1.5),
        wave_heading_deg=90.0,
        speed_m_s=0.0,
        duration_s=60.0,
        seed=5,
    )
    described = motion.describe()
    assert described["sea_state"] == {
        "significant_wave_height_m": 4.5,
        "peak_period_s": 11.0,
        "peak_enhancement": 2.0,
        "spreading_exponent": 10.0,
    }
    assert described["hull"]["length_m"] == 80.0
    assert described["hull"]["roll_gyration_radius_m"] == pytest.approx(0.4 * 14.0)
    assert (described["wave_heading_deg"], described["speed_m_s"], described["seed"]) == (
        90.0,
        0.0,
        5,
    )
    assert described["duration_s"] == 60.0
    deck = default_sea_deck_motion(0.0, deck_point_in_ship_m=(10.0, -2.0, 5.0))
    assert deck.deck_point_in_ship_m == (10.0, -2.0, 5.0)


def test_out_of_range_options_raise_parameter_errors():
    with pytest.raises(ParameterError):
        research_vessel_hull(block_coefficient=1.5)
    with pytest.raises(ParameterError):
        trial_sea_state(significant_wave_height_m=-1.0)
    with pytest.raises(ParameterError):
        default_sea_ship_motion(speed_m_s=-2.0)


def test_presets_import_neither_controllers_nor_validation():
    code = (
        "import sys, rmp_pin.presets, rmp_pin.motion.sea_state_ship_motion;"
        "print([m for m in sys.modules if m.split('.')[0] in ('controllers', 'validation')])"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert result.stdout.strip() == "[]"
