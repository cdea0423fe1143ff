"""Fixtures of the controller tests: observations built the way the simulation loop does."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
from numpy.typing import NDArray

from rmp_pin.controller import Observation
from rmp_pin.motion.deck_motion import DeckState
from rmp_pin.person.model import RmpModel

ObservationFactory = Callable[
    [RmpModel, NDArray[np.float64], NDArray[np.float64], DeckState], Observation
]


def make_observation(
    rmp: RmpModel, q_person: NDArray[np.float64], v_person: NDArray[np.float64], deck: DeckState
) -> Observation:
    """The observation :func:`rmp_pin.simulation.simulate` would build for this state."""
    return Observation.of_state(rmp, deck, q_person, v_person)


@pytest.fixture
def observation() -> ObservationFactory:
    """``observation(rmp, q_person, v_person, deck)`` as the simulation loop builds it."""
    return make_observation
