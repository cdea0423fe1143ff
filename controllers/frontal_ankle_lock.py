"""A controller wrapper for the planar IP: no torque on the locked frontal ankle axis.

:class:`rmp_pin.person.planar_rmp_model.PlanarRmpModel` welds ``ankle_roll``; the weld carries the
frontal moment, so the inner controller's roll torque is dropped (its pitch, leg and mass
commands pass unchanged). With a zero roll torque the welded coordinate stays exactly at
zero (see that module). Run on a model that is not welded, the person would have no
frontal ankle torque at all — not the planar IP — so the first step refuses it.
"""

from __future__ import annotations

import numpy as np

from rmp_pin.controller import Command, Controller, Observation
from rmp_pin.exceptions import SimulationError
from rmp_pin.person.planar_rmp_model import PlanarRmpModel

V_ANKLE_ROLL = 0
"""Index of ``ankle_roll`` in the person's velocity and torque vectors."""


class FrontalAnkleLock(Controller):
    """Runs ``inner`` with its ``ankle_roll`` torque set to zero.

    Args:
        inner: The controller of the unlocked model (the IP's ankle strategy).
    """

    def __init__(self, inner: Controller) -> None:
        self.inner = inner
        self.name = f"{inner.name}+frontal_ankle_lock"

    def reset(self) -> None:
        """Reset the inner controller."""
        self.inner.reset()

    def step(self, observation: Observation, dt: float) -> Command:
        """The inner command with the roll torque zeroed."""
        if not isinstance(observation.rmp, PlanarRmpModel):
            raise SimulationError(
                "FrontalAnkleLock runs on a PlanarRmpModel (ankle_roll welded), got "
                f"{type(observation.rmp).__name__}: build the model with Setup.rmp_model()"
            )
        command = self.inner.step(observation, dt)
        tau = np.array(command.tau, dtype=float)
        tau[V_ANKLE_ROLL] = 0.0
        return Command(tau, command.strategy, dict(command.info))

    def describe(self) -> dict[str, object]:
        """Name and the inner controller's description."""
        return {"name": self.name, "inner": self.inner.describe()}
