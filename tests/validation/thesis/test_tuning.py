"""Gain tuning (thesis §5.2): the search on known objectives, the score, the split, recovery.

The recovery tests simulate: "observed" MIIs are the simulator's own at a known COP gain
``g*``, and tuning from the thesis's 0.78 must find a gain that reproduces them (F1 = 1)
within the range of gains that the data can tell apart from ``g*``.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rmp_pin.exceptions import ParameterError
from rmp_pin.motion.deck_motion import DeckMotion
from rmp_pin.motion.ship_motion import RegularWaveShipMotion
from validation.cli.main import main
from validation.thesis.gain_search import EVALUATION_COLUMNS, double_halve_search
from validation.thesis.tuning import (
    THESIS_COP_GAIN,
    TUNING_COLUMNS,
    TuningTrial,
    agreement_score,
    evaluate,
    predict_mii_times,
    train_test_split,
    tune_gain,
)


def log_peak(optimum: float):
    """A unimodal objective of ``log(gain)`` with its maximum at ``optimum``."""
    return lambda gain: -((math.log(gain) - math.log(optimum)) ** 2)


# --- the search -------------------------------------------------------------------------


@pytest.mark.parametrize("optimum", [0.05, 0.3, 0.78, 1.0, 7.3, 40.0])
def test_search_finds_a_log_scale_peak_below_or_above_the_start_to_the_resolution(optimum):
    result = double_halve_search(log_peak(optimum), THESIS_COP_GAIN, min_ratio=1.02)
    assert result.converged
    assert result.resolution_ratio <= 1.02
    assert abs(math.log(result.best_gain / optimum)) < math.log(result.resolution_ratio)


@settings(max_examples=40, deadline=None)
@given(
    log_optimum=st.floats(min_value=-5.0, max_value=5.0),
    log_start=st.floats(min_value=-5.0, max_value=5.0),
    width=st.floats(min_value=0.5, max_value=10.0),
)
def test_search_brackets_the_maximiser_of_any_unimodal_objective(log_optimum, log_start, width):
    # A peak of any width; at least exp(-400) far from it, so never a flat plateau.
    def objective(gain):
        return math.exp(-(((math.log(gain) - log_optimum) / width) ** 2))

    result = double_halve_search(objective, math.exp(log_start), bounds=(1e-4, 1e4))
    assert result.converged
    optimum, r = math.exp(log_optimum), result.resolution_ratio
    assert optimum / r < result.best_gain < optimum * r


def test_search_starts_with_the_thesis_start_doubled_and_halved():
    result = double_halve_search(log_peak(5.0), 0.78)
    first = result.evaluations.iloc[:3]
    np.testing.assert_allclose(first["gain"], [0.78, 1.56, 0.39])
    assert list(first["phase"]) == ["start", "double_halve", "double_halve"]
    # It then keeps doubling while the score improves: 3.12, 6.24, then 12.48 is worse.
    coarse = result.evaluations[result.evaluations["phase"] == "double_halve"]
    np.testing.assert_allclose(coarse["gain"], [1.56, 0.39, 3.12, 6.24, 12.48])
    assert list(result.evaluations.columns) == list(EVALUATION_COLUMNS)


def test_search_evaluates_each_gain_once():
    calls = []

    def objective(gain):
        calls.append(gain)
        return log_peak(2.2)(gain)

    result = double_halve_search(objective, 0.78)
    assert len(calls) == len(result.evaluations) == len(set(calls))


def test_search_keeps_the_start_on_a_flat_objective():
    result = double_halve_search(lambda gain: 0.5, 0.78)
    assert result.best_gain == 0.78
    assert result.converged


def test_search_never_evaluates_outside_the_bounds_and_stops_at_them():
    result = double_halve_search(log_peak(500.0), 0.78, bounds=(0.1, 10.0))
    assert result.evaluations["gain"].between(0.1, 10.0).all()
    assert 10.0 / 1.05 < result.best_gain <= 10.0


def test_search_stops_at_the_evaluation_budget_with_the_best_seen_so_far():
    result = double_halve_search(log_peak(1000.0), 0.78, max_evaluations=5)
    assert not result.converged
    assert len(result.evaluations) == 5
    assert result.best_gain == result.evaluations["gain"].max() == 0.78 * 2**3


def test_search_refuses_a_start_outside_the_bounds():
    with pytest.raises(ParameterError) as error:
        double_halve_search(log_peak(1.0), 50.0, bounds=(0.1, 10.0))
    assert error.value.field == "start"


# --- the score --------------------------------------------------------------------------


def counts(ident, pred, cor, fp):
    return {"ident": ident, "pred": pred, "cor": cor, "fp": fp}


def test_score_is_the_hand_computed_f1():
    # Recall 2/4, precision (5 - 2)/5: F1 = 2 * 0.6 * 0.5 / 1.1.
    assert agreement_score(counts(4, 5, 2, 2)) == pytest.approx(0.6 / 1.1)


def test_score_punishes_predicting_an_mii_every_few_seconds():
    observed = {"ident": 3, "cor": 3}
    every_5_s = {"pred": 60, "fp": 57}  # 300 s of predictions, each observation confirmed
    assert agreement_score({**observed, **every_5_s}) < 0.1
    assert agreement_score(counts(3, 3, 3, 0)) == 1.0


def test_score_is_zero_for_a_silent_model_and_one_when_nothing_happens():
    assert agreement_score(counts(5, 0, 0, 0)) == 0.0
    assert agreement_score(counts(0, 2, 0, 2)) == 0.0
    assert agreement_score(counts(0, 0, 0, 0)) == 1.0


def test_score_stays_at_most_one_when_one_prediction_confirms_several_observations():
    # 2 Cor / (Ident + Pred) would give 6 / 4 here.
    assert agreement_score(counts(3, 1, 3, 0)) == 1.0


# --- trials and the split ---------------------------------------------------------------

#: A strong regular deck (6° roll at 9.5 s): at 90° it makes the RMP lunge every few waves.
STRONG_REGULAR = RegularWaveShipMotion(
    amplitude=(0.15, 0.35, 0.9, np.deg2rad(6.0), np.deg2rad(2.0), np.deg2rad(0.8))
)
STILL_ROLL = DeckMotion.from_stance_deg(STRONG_REGULAR, 90.0)


def trial(trial_id, group="", times=()):
    return TuningTrial(trial_id, STILL_ROLL, times, duration_s=10.0, group=group)


def test_trial_sorts_its_observed_times_and_refuses_negative_ones():
    assert trial("a", times=(9.0, 2.0)).observed_mii_times_s == (2.0, 9.0)
    with pytest.raises(ParameterError) as error:
        trial("a", times=(-1.0,))
    assert error.value.field == "observed_mii_times_s"


def test_trial_on_an_unbounded_motion_needs_a_duration():
    with pytest.raises(ParameterError) as error:
        TuningTrial("a", STILL_ROLL)
    assert error.value.field == "duration_s"


def test_split_is_deterministic_disjoint_and_complete():
    trials = [trial(f"t{i}") for i in range(10)]
    train, test = train_test_split(trials, test_fraction=0.3, seed=4)
    again = train_test_split(trials, test_fraction=0.3, seed=4)
    assert (train, test) == again
    assert len(test) == 3
    assert {t.trial_id for t in train}.isdisjoint(t.trial_id for t in test)
    assert sorted(t.trial_id for t in train + test) == sorted(t.trial_id for t in trials)
    splits = {tuple(t.trial_id for t in train_test_split(trials, 0.3, s)[1]) for s in range(6)}
    assert len(splits) > 1  # the seed matters


def test_split_keeps_every_trial_of_a_participant_on_one_side():
    trials = [trial(f"{p}-{r}", group=p) for p in ("Q1", "Q2", "Q3", "D2") for r in range(3)]
    for seed in range(5):
        train, test = train_test_split(trials, test_fraction=0.5, seed=seed)
        assert {t.group for t in train}.isdisjoint(t.group for t in test)
        assert len(test) == 6


def test_split_refuses_one_group_and_a_fraction_outside_zero_one():
    with pytest.raises(ParameterError):
        train_test_split([trial("a", "Q3"), trial("b", "Q3")], 0.5)
    with pytest.raises(ParameterError) as error:
        train_test_split([trial("a"), trial("b")], 1.0)
    assert error.value.field == "test_fraction"


def test_evaluate_refuses_duplicate_trial_ids():
    with pytest.raises(ParameterError) as error:
        evaluate(0.78, [trial("a"), trial("a")])
    assert error.value.value == ["a"]


def test_evaluate_in_worker_processes_gives_the_same_table_as_in_this_one():
    trials = [trial("a", times=(1.4, 2.5)), trial("b", times=(7.0,))]
    serial = evaluate(0.78, trials)
    pd.testing.assert_frame_equal(evaluate(0.78, trials, workers=2), serial)
    assert list(serial.index) == ["a", "b", "Total"]
    assert serial.loc["a", "cor"] == 2  # the regular deck at 90° makes the RMP lunge twice


# --- recovery of a known gain -----------------------------------------------------------


def regular_sea(scale: float) -> DeckMotion:
    """The strong regular deck at ``scale`` times its amplitudes, the person facing port.

    At 0.6-0.7 of these amplitudes the RMP is near its balance limit, so the COP gain
    decides whether some wave crests cause an MII (measured when writing these tests).
    """
    base = STRONG_REGULAR
    ship = RegularWaveShipMotion(amplitude=tuple(scale * a for a in base.amplitude))
    return DeckMotion.from_stance_deg(ship, 90.0)


def observed_at(true_gain: float, trial_id: str, deck: DeckMotion, duration_s: float):
    blank = TuningTrial(trial_id, deck, duration_s=duration_s)
    times = predict_mii_times(blank, true_gain)
    return TuningTrial(trial_id, deck, tuple(times), duration_s=duration_s)


def test_tuning_recovers_a_gain_above_the_thesis_start():
    # At 0.7 x the regular sea over 25 s, with g* = 1.5 the RMP lunges at 12.4 s and 21.2 s.
    # Gains below about 1.3 add an MII near 3 s (a false positive); gains above about 2.2
    # lose the one near 12 s (a false negative). So F1 = 1 on about (1.3, 2.2): the data
    # identify g* = 1.5 to within a factor 1.5, and no better.
    true_gain = 1.5
    observed = observed_at(true_gain, "regular-0.7", regular_sea(0.7), 25.0)
    assert len(observed.observed_mii_times_s) == 2
    at_start = evaluate(THESIS_COP_GAIN, [observed]).loc["Total"]
    assert at_start["fp"] >= 1  # the start is wrong, and the score can tell

    result = tune_gain([observed], start=THESIS_COP_GAIN)

    assert result.converged
    assert result.best_score == 1.0
    assert evaluate(true_gain, [observed]).loc["Total", "f1"] == 1.0
    assert true_gain / 1.5 < result.best_gain < true_gain * 1.5
    assert list(result.evaluations.columns) == list(TUNING_COLUMNS)
    assert result.evaluations.loc[0, "gain"] == THESIS_COP_GAIN
    assert result.evaluations.loc[0, "score"] < 1.0


def test_tuning_recovers_a_gain_below_the_thesis_start():
    # At 0.6 x the regular sea over 35 s, with g* = 0.4 the RMP lunges once, at 31.1 s;
    # gains above about 0.65 keep it balanced throughout (a false negative, F1 = 0) and
    # every gain down to 0.1 (measured) still predicts that one MII. The data identify an
    # upper bound only: the tuned gain must lie below 0.65 = 1.6 g*.
    true_gain = 0.4
    observed = observed_at(true_gain, "regular-0.6", regular_sea(0.6), 35.0)
    assert len(observed.observed_mii_times_s) == 1

    result = tune_gain([observed], start=THESIS_COP_GAIN)

    assert result.best_score == 1.0
    assert result.evaluations.loc[0, "score"] == 0.0
    assert result.best_gain < 1.6 * true_gain


# --- the command line -------------------------------------------------------------------


def test_tune_command_tunes_on_some_trials_scores_the_others_and_writes_the_evaluations(
    tmp_path, capsys
):
    trials_csv = tmp_path / "trials.csv"
    trials_csv.write_text(
        "trial_id,motion,stance_deg,mii_times_s,duration_s,group\n"
        "a,regular,90,1.4;2.5,4,P1\n"
        "b,regular,90,,4,P2\n"
    )
    out = tmp_path / "evaluations.csv"
    argv = ["tune", str(trials_csv), "--test-fraction", "0.5", "--max-evaluations", "3"]
    assert main([*argv, "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "training trials" in printed and "held-out trials" in printed
    written = pd.read_csv(out)
    assert list(written.columns) == list(TUNING_COLUMNS)
    np.testing.assert_allclose(written["gain"], [0.78, 1.56, 0.39])


def test_tune_command_names_the_bad_cell_of_the_trials_file(tmp_path, capsys):
    trials_csv = tmp_path / "trials.csv"
    trials_csv.write_text(
        "trial_id,motion,stance_deg,mii_times_s,duration_s\na,regular,90,1.4;soon,4\n"
    )
    assert main(["tune", str(trials_csv)]) == 2
    error = capsys.readouterr().err
    assert "row 0" in error and "mii_times_s" in error
