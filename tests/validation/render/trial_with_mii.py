"""A short simulated trial with one synthetic MII, for the rendering and plotting tests.

The PD hold never switches strategy, so it produces no MII by itself; the events table
gets one MII row, as the balance controllers' detector would write it.
"""

from __future__ import annotations

import numpy as np

import rmp_pin
from controllers.joint_pd import JointPdController
from rmp_pin.mii import Event, events_frame
from rmp_pin.simulation import simulate
from rmp_pin.trial import Trial

MII_TIME_S = 1.0
MII_ICP_IN_FOOT_M = (0.05, 0.21)


def trial_with_mii(duration_s: float = 3.0) -> Trial:
    """``duration_s`` of the built-in regular sea at a 90° stance, one MII at 1 s."""
    deck = rmp_pin.DeckMotion.from_stance_deg(rmp_pin.RegularWaveShipMotion(), 90.0)
    trial = simulate(deck, JointPdController(), duration_s=duration_s)
    mii = Event(MII_TIME_S, "mii", "left", np.array(MII_ICP_IN_FOOT_M), np.array([0.0, 0.19]))
    trial.events = events_frame([mii], "rmp")
    # A strategy change, so the caption and plots have more than one strategy to show.
    trial.timeseries.loc[trial.timeseries["time_s"] >= MII_TIME_S, "strategy"] = "ankle_hip"
    return trial
