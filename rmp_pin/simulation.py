"""The simulation loop: a controller at a fixed period, the dynamics integrated between.

Each control period ``T``:

1. the observation at ``t_k`` (person state, deck state, COM, apparent gravity, ICP);
2. ``command = controller.step(observation, T)``, held constant over ``[t_k, t_k + T)``
   (zero-order hold);
3. the recorded row at ``t_k``: state, COM, ICP, the COP and foot wrench that this command
   produces at ``t_k``, torques and strategy;
4. the MII detector's update (thesis §5.5); it may ask for a reset of the person to the
   upright state at rest relative to the deck (the setpoints, whatever ``initial_state``
   the trial started from);
5. the integrator advances the state to ``t_{k+1}``.

With the fixed-step :class:`~rmp_pin.dynamics.integrators.Rk4` the deck is sampled once,
vectorised,
at every stage time before the loop starts. The sampling and the loop run with one
BLAS thread (``threadpoolctl``). It is deterministic: the same inputs give byte-identical
outputs.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from threadpoolctl import threadpool_limits

from rmp_pin.balance import (
    centre_of_pressure,
)
from rmp_pin.controller import Command, Controller, Observation
from rmp_pin.dynamics.deck_dynamics import forward_dynamics_full, person_acceleration_full
from rmp_pin.dynamics.integrators import Integrator, Rk4
from rmp_pin.dynamics.kernel import CompiledDynamics, compiled_dynamics
from rmp_pin.exceptions import ParameterError, SimulationError
from rmp_pin.mii import Event, MiiDetector, StepInfo, events_frame
from rmp_pin.motion.deck_motion import DeckMotion, DeckState
from rmp_pin.person.model import NQ_DECK, NQ_PERSON, NV_DECK, NV_PERSON, RmpModel
from rmp_pin.trial import Trial, timeseries_frame

DYNAMICS_ROUTES = ("compiled", "python")
"""Values of :attr:`SimulationSettings.dynamics`."""


@dataclass(frozen=True)
class SimulationSettings:
    """Settings of the simulation loop.

    Attributes:
        control_period_s: Controller period [s] (default 0.01: 100 Hz).
        integrator: Integrator between control instants (default: RK4, 0.01-s step —
            one step per control period; ``Rk4(step_s=0.005)`` or
            ``CashKarp45()`` for tighter accuracy).
        dynamics: ``"compiled"`` (default): with the fixed-step :class:`Rk4` and no
            ``disturbance``, each period's dynamics and RK4 stages run in one call to
            the compiled kernel (:mod:`rmp_pin.dynamics.kernel`; same arithmetic, trials ~1.6×
            faster); otherwise, and with ``"python"``, they run in Python
            (:mod:`rmp_pin.dynamics.deck_dynamics`, :mod:`rmp_pin.dynamics.integrators`).
    """

    control_period_s: float = 0.01
    integrator: Integrator = field(default_factory=lambda: Rk4(step_s=0.01))
    dynamics: str = "compiled"

    def __post_init__(self) -> None:
        if self.dynamics not in DYNAMICS_ROUTES:
            raise ParameterError(
                "dynamics",
                self.dynamics,
                " or ".join(repr(r) for r in DYNAMICS_ROUTES),
                "SimulationSettings",
            )
        if not (1e-4 <= self.control_period_s <= 0.1):
            raise ParameterError(
                "control_period_s",
                self.control_period_s,
                "1e-4 <= value <= 0.1 s",
                "SimulationSettings",
            )

    def describe(self) -> dict[str, object]:
        """JSON-serialisable description."""
        return {
            "control_period_s": self.control_period_s,
            "integrator": self.integrator.describe(),
            "dynamics": self.dynamics,
        }


class _DeckSampler:
    """Deck states at the stage times of a fixed-step integrator, sampled once.

    Stage times lie on a uniform grid ``t0 + i·spacing``; a time off the grid (an
    adaptive integrator's) is sampled on demand.
    """

    def __init__(self, deck_motion: DeckMotion, t0: float, spacing: float, count: int) -> None:
        self.deck_motion = deck_motion
        self.t0 = t0
        self.inv_spacing = 1.0 / spacing
        traj = deck_motion.sample(t0 + spacing * np.arange(count))
        self.times = traj.time_s
        self.q = traj.configuration()
        self.v = traj.velocity_foot_local
        self.a = traj.acceleration_foot_local
        self.rotation = traj.rotation_foot_to_world
        self.position = traj.position_foot_in_world
        # The times as Python floats: the hot path's look-up then needs no numpy scalar.
        self._times_list: list[float] = self.times.tolist()
        # Whole-model q and v, refilled at each call (the dynamics reads them at once).
        self._q_full = np.empty(self.q.shape[1] + NQ_PERSON)
        self._v_full = np.empty(self.v.shape[1] + NV_PERSON)

    def index(self, t: float) -> int | None:
        i = int((t - self.t0) * self.inv_spacing + 0.5)
        times = self._times_list
        if 0 <= i < len(times) and abs(times[i] - t) < 1e-9:
            return i
        return None

    def full_state(
        self, t: float, q_person: NDArray[np.float64], v_person: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """``(q, v, a_deck)`` of the whole model at ``t``.

        ``q`` and ``v`` are this sampler's buffers, overwritten by the next call: use them
        (or copy them) before calling again.
        """
        i = self.index(t)
        if i is None:
            deck = self.deck_motion.state(t)
            qd, vd, ad = (
                deck.configuration(),
                deck.velocity_foot_local,
                deck.acceleration_foot_local,
            )
        else:
            qd, vd, ad = self.q[i], self.v[i], self.a[i]
        q_full, v_full = self._q_full, self._v_full
        q_full[:NQ_DECK] = qd
        q_full[NQ_DECK:] = q_person
        v_full[:NV_DECK] = vd
        v_full[NV_DECK:] = v_person
        return q_full, v_full, ad

    def state(self, t: float) -> DeckState:
        i = self.index(t)
        if i is None:
            return self.deck_motion.state(t)
        return self.state_at(i)

    def state_at(self, i: int) -> DeckState:
        """The deck's state at sample ``i``."""
        return DeckState(
            self._times_list[i], self.position[i], self.rotation[i], self.v[i], self.a[i]
        )


def _grid(period: float, n_ticks: int, integrator: Integrator) -> tuple[float, int]:
    """Spacing and count of the deck-sampling grid.

    Every stage time of a fixed-step RK4 (half steps), or only the control instants for
    an adaptive integrator.
    """
    if isinstance(integrator, Rk4):
        n_sub = integrator.steps_for(period)
        return period / (2 * n_sub), 2 * n_sub * n_ticks + 1
    return period, n_ticks + 1


def simulate(
    deck_motion: DeckMotion,
    controller: Controller,
    *,
    rmp: RmpModel | None = None,
    duration_s: float = 10.0,
    start_s: float | None = None,
    settings: SimulationSettings | None = None,
    detector: MiiDetector | None = None,
    model_name: str = "rmp",
    initial_state: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None,
    disturbance: Callable[[float], NDArray[np.float64]] | None = None,
    progress: Callable[[int], None] | None = None,
) -> Trial:
    """Simulate one trial.

    Args:
        deck_motion: The foot frame's motion.
        controller: The balance controller.
        rmp: The model; default ``RmpModel()`` (thesis §4.4 parameters).
        duration_s: Simulated time [s].
        start_s: Start time [s]; default the ship motion's start.
        settings: Control period and integrator.
        detector: MII detector; ``None`` records no events and never resets.
        model_name: Name stored in the events and metadata ("rmp", "ip", ...).
        initial_state: ``(q_person, v_person)``; default upright at rest on the deck.
        disturbance: Optional extra generalised force ``f(t) -> (9,)`` added to the
            command while integrating (pushes, tests).
        progress: Called with the number of control periods done since the last call.

    Returns:
        The :class:`~rmp_pin.trial.Trial` (time series, events, metadata).
    """
    rmp = rmp or RmpModel()
    settings = settings or SimulationSettings()
    if not (duration_s > 0.0 and math.isfinite(duration_s)):
        raise ParameterError("duration_s", duration_s, "a finite duration > 0 s", "simulate")
    t0 = deck_motion.ship_motion.start_s if start_s is None else float(start_s)
    available = deck_motion.ship_motion.start_s + deck_motion.ship_motion.duration_s
    if t0 + duration_s > available + 1e-9:
        raise ParameterError(
            "duration_s",
            duration_s,
            f"<= {available - t0:g} s (the deck motion ends at {available:g} s)",
            "simulate",
        )
    period = settings.control_period_s
    # Whole control periods that fit: a record of 10.006 s gives 1000 periods (10.00 s),
    # never a period past its end.
    n_ticks = math.floor(duration_s / period + 1e-9)
    if n_ticks < 1:
        raise ParameterError(
            "duration_s", duration_s, f">= one control period ({period:g} s)", "simulate"
        )
    spacing, count = _grid(period, n_ticks, settings.integrator)
    # One BLAS thread here too: the sampling's matrix products are small, and a second
    # OpenBLAS thread spinning after them slowed trials run side by side in worker
    # processes (a sweep, the demo) by ~45 % (2 workers on 2 cores: 1.5× instead of 2.0×).
    with threadpool_limits(limits=1, user_api="blas"):
        sampler = _DeckSampler(deck_motion, t0, spacing, count)
    # The compiled route: per period one kernel call each for the observation's COM, the
    # recorded row's dynamics and the RK4 steps, on the deck samples handed over once
    # (tick k is sample ``stride·k`` of the half-step grid).
    kernel: CompiledDynamics | None = None
    integrator = settings.integrator
    stride, n_sub, h_sub = 0, 0, 0.0
    if settings.dynamics == "compiled" and isinstance(integrator, Rk4) and disturbance is None:
        kernel = compiled_dynamics(rmp)
        kernel.set_deck(sampler.q, sampler.v, sampler.a)
        n_sub = integrator.steps_for(period)
        stride, h_sub = 2 * n_sub, period / n_sub

    q_upright = rmp.neutral_person_configuration()
    if initial_state is None:
        q, v = q_upright.copy(), np.zeros(9)
    else:
        q, v = np.array(initial_state[0], float), np.array(initial_state[1], float)
    controller.reset()
    if detector is not None:
        detector.reset()

    tau_held = np.zeros(9)

    def applied(t: float) -> NDArray[np.float64]:
        return tau_held if disturbance is None else tau_held + disturbance(t)

    full_state = sampler.full_state  # bound once: looked up three times per period

    def accel(t: float, q_p: NDArray[np.float64], v_p: NDArray[np.float64]) -> NDArray[np.float64]:
        q_full, v_full, a_deck = full_state(t, q_p, v_p)
        tau = tau_held if disturbance is None else tau_held + disturbance(t)
        return person_acceleration_full(rmp, q_full, v_full, a_deck, tau)

    rows: list[NDArray[np.float64]] = []
    strategies: list[str] = []
    infos: list[dict[str, float | str]] = []
    events: list[Event] = []
    # Every matrix here is tiny (9×9): a multi-threaded BLAS only adds synchronisation
    # (one BLAS thread makes a trial ~1.6× faster on 2 cores), as for the sampling above.
    # Bound to locals: the loop runs every control period.
    deck_state, advance, step = sampler.state, settings.integrator.advance, controller.step
    try:
        with threadpool_limits(limits=1, user_api="blas"):
            for k in range(n_ticks + 1):
                t = t0 + k * period
                if kernel is None:
                    obs = Observation.of_state(rmp, deck_state(t), q, v, t)
                else:
                    i_tick = stride * k
                    obs = Observation.of_state(
                        rmp, sampler.state_at(i_tick), q, v, t, kernel.com(q, v)
                    )
                com, icp = obs.com, obs.capture_point_in_foot
                command: Command = step(obs, period)
                tau_held = np.asarray(command.tau, dtype=float)
                # A sum is finite only if every entry is (or it overflowed: absurd torques anyway);
                # summed as Python floats, cheaper than ndarray.sum on 9 entries.
                if tau_held.shape != (NV_PERSON,) or not math.isfinite(sum(tau_held.tolist())):
                    raise SimulationError(
                        f"controller {controller.name!r} returned tau={tau_held!r} "
                        f"at t = {t:.3f} s: expected 9 finite values"
                    )
                first_acceleration: NDArray[np.float64] | None
                if kernel is None:
                    q_full, v_full, a_deck = full_state(t, q, v)
                    dyn = forward_dynamics_full(rmp, q_full, v_full, a_deck, applied(t))
                    first_acceleration, wrench = dyn.acceleration, dyn.wrench_deck_on_foot
                    q_deck = q_full[:NQ_DECK]
                else:
                    first_acceleration, wrench = kernel.dynamics(i_tick, q, v, tau_held)
                    q_deck = sampler.q[i_tick]
                cop = centre_of_pressure(wrench)
                rows.append(
                    np.concatenate(
                        [
                            [t],
                            q,
                            v,
                            com.position_com_in_foot,
                            com.velocity_com_in_foot,
                            icp,
                            cop,
                            wrench,
                            tau_held,
                            q_deck,
                        ]
                    )
                )
                strategies.append(command.strategy)
                infos.append(command.info)
                if detector is not None:
                    new_events, must_reset = detector.update(
                        StepInfo(
                            t,
                            q,
                            command.strategy,
                            icp,
                            com.position_com_in_foot,
                            cop,
                            float(wrench[2]),
                        )
                    )
                    events.extend(new_events)
                    if must_reset:
                        q, v = q_upright.copy(), np.zeros(9)
                        controller.reset()
                        first_acceleration = None
                if k == n_ticks:
                    break
                if kernel is None:
                    q, v = advance(rmp, accel, t, q, v, period, first_acceleration)
                else:
                    q, v = kernel.rk4(i_tick, n_sub, h_sub, q, v, tau_held, first_acceleration)
                if not math.isfinite(sum(q.tolist()) + sum(v.tolist())):
                    raise SimulationError(
                        f"the state became non-finite at t = {t + period:.3f} s; "
                        "try a smaller integrator step"
                    )
                if progress is not None and (k + 1) % 100 == 0:
                    progress(100)
    finally:
        if kernel is not None:
            kernel.clear_deck()
    if progress is not None:
        progress(n_ticks % 100)
    metadata = {
        "model": model_name,
        "parameters": rmp.parameters.to_dict(),
        "controller": controller.describe(),
        "detector": detector.describe() if detector is not None else None,
        "deck": deck_motion.describe(),
        "settings": settings.describe(),
        "start_s": t0,
        "duration_s": n_ticks * period,
        "requested_duration_s": duration_s,
    }
    return Trial(
        timeseries_frame(np.vstack(rows), strategies, infos),
        events_frame(events, model_name),
        metadata,
    )


__all__ = ["DYNAMICS_ROUTES", "SimulationSettings", "simulate"]
