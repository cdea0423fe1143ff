"""The deck's states at a trial's integrator stage times, sampled ahead, a span of ticks at a time.

A fixed-step :class:`~rmp_pin.dynamics.integrators.Rk4` evaluates the dynamics at every half
step: with ``n_sub`` steps per control period those stage times are the uniform grid
``t0 + i·spacing``, ``spacing = period / (2 n_sub)``, and control tick ``k`` is sample
``stride·k`` (``stride = 2 n_sub``). An adaptive integrator's grid is the control instants
(``stride = 1``); its other stage times are sampled on demand.

The sampler holds the samples of one span of ticks ``[first_tick, last_tick]`` (both
ends included: the last period's RK4 stages reach the next tick) and is vectorised over it
(:meth:`~rmp_pin.motion.deck_motion.DeckMotion.sample`). A span's samples are exactly the
whole grid's rows (:meth:`~rmp_pin.motion.deck_motion.DeckMotion.sample_grid`), so a trial
sampled in spans equals one sampled at once.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from threadpoolctl import threadpool_limits

from rmp_pin.motion.deck_motion import DeckMotion, DeckState, TimeGrid

#: Two stage times per RK4 step: its start and its midpoint (the end is the next start).
RK4_SAMPLES_PER_STEP = 2

#: Tolerance of the look-up of a stage time on the grid [s].
_ON_GRID_TOLERANCE_S = 1e-9


class DeckSampler:
    """Deck states on a trial's stage-time grid, one span of control ticks at a time.

    Args:
        deck_motion: The foot frame's motion.
        t0: Time of tick 0 [s].
        period: Control period [s].
        n_ticks: Control periods in the trial (ticks ``0 … n_ticks``).
        rk4_steps_per_period: RK4 steps per control period, or ``None`` for an adaptive
            integrator (the grid is then the control instants).
    """

    def __init__(
        self,
        deck_motion: DeckMotion,
        t0: float,
        period: float,
        n_ticks: int,
        rk4_steps_per_period: int | None,
    ) -> None:
        self.deck_motion = deck_motion
        self.stride = (
            1 if rk4_steps_per_period is None else RK4_SAMPLES_PER_STEP * rk4_steps_per_period
        )
        self.grid = TimeGrid(t0, period / self.stride, self.stride * n_ticks + 1)
        self._inv_spacing = 1.0 / self.grid.spacing_s
        self.first_sample = 0
        self._times: list[float] = []
        self.clear()

    def load(self, first_tick: int, last_tick: int) -> None:
        """Sample the stage times of ticks ``first_tick … last_tick`` (both included).

        One BLAS thread: the sampling's matrix products are small, and a second OpenBLAS
        thread spinning after them slowed trials run side by side in worker processes (a
        sweep, the demo) by ~45 % (2 workers on 2 cores: 1.5× instead of 2.0×).
        """
        start, stop = self.stride * first_tick, self.stride * last_tick + 1
        self.clear()  # the previous span's samples are not alive beside the new ones
        with threadpool_limits(limits=1, user_api="blas"):
            trajectory = self.deck_motion.sample_grid(self.grid, start, stop)
        self.first_sample = start
        self.q = trajectory.configuration()
        self.v = trajectory.velocity_foot_local
        self.a = trajectory.acceleration_foot_local
        self.rotation = trajectory.rotation_foot_to_world
        self.position = trajectory.position_foot_in_world
        self._times = trajectory.time_s.tolist()

    def clear(self) -> None:
        """Hold no samples (they are ~0.5 kB per control period)."""
        self.q, self.v, self.a = np.zeros((0, 7)), np.zeros((0, 6)), np.zeros((0, 6))
        self.rotation, self.position = np.zeros((0, 3, 3)), np.zeros((0, 3))
        self._times = []

    def row_of_tick(self, k: int) -> int:
        """The row of the loaded span that holds tick ``k``."""
        return self.stride * k - self.first_sample

    def row_of_time(self, t: float) -> int | None:
        """The row of the loaded span at time ``t``, or ``None`` if ``t`` is off it."""
        i = int((t - self.grid.t0_s) * self._inv_spacing + 0.5) - self.first_sample
        times = self._times
        if 0 <= i < len(times) and abs(times[i] - t) < _ON_GRID_TOLERANCE_S:
            return i
        return None

    def deck_at_time(
        self, t: float
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """``(q_deck, v_deck, a_deck)`` at ``t``: a loaded sample, else sampled now."""
        i = self.row_of_time(t)
        if i is None:
            deck = self.deck_motion.state(t)
            return deck.configuration(), deck.velocity_foot_local, deck.acceleration_foot_local
        return self.q[i], self.v[i], self.a[i]

    def state(self, t: float) -> DeckState:
        """The deck's state at ``t``: a loaded sample, else sampled now."""
        i = self.row_of_time(t)
        if i is None:
            return self.deck_motion.state(t)
        return self.state_at_row(i)

    def state_at_row(self, i: int) -> DeckState:
        """The deck's state at row ``i`` of the loaded span."""
        return DeckState(self._times[i], self.position[i], self.rotation[i], self.v[i], self.a[i])


__all__ = ["RK4_SAMPLES_PER_STEP", "DeckSampler"]
