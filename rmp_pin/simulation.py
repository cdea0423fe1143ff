"""The simulation loop: a controller at a fixed period, the dynamics integrated between.

Each control period ``T``:

1. the observation at ``t_k`` (person state, deck state, COM, apparent gravity, ICP);
2. ``command = controller.step(observation, T)``, held constant over ``[t_k, t_k + T)``
   (zero-order hold);
3. the recorded row at ``t_k``: state, COM, ICP, the COP and foot wrench that this command
   produces at ``t_k``, torques and strategy;
4. the MII detector's update (thesis §5.5); it may ask for a reset of the person to the
   upright state at rest relative to the deck (the setpoints, whatever ``initial_state``
   the trial started from); then the recovery (:mod:`rmp_pin.recovery`): it ends the
   MIIs and, with ``recovery="step"``, may move the foot on the deck (the person's state
   carried across) in place of the IP's reset; after a reset or a step the controller
   is reset and steps again from the new state, and that command is held over the
   period;
5. the integrator advances the state to ``t_{k+1}``.

The dynamics run through one :class:`~rmp_pin.dynamics.routes.DynamicsRoute`: the compiled
kernel or Python (:attr:`SimulationSettings.dynamics`). The deck is sampled ahead,
vectorised, at every stage time (:class:`~rmp_pin.motion.deck_sampler.DeckSampler`); the
:class:`~rmp_pin.recorder.TimeseriesRecorder` fills each row by the schema's named blocks
(:mod:`rmp_pin.schema`). Both work a chunk of :attr:`SimulationSettings.chunk_ticks`
control instants at a time, and each chunk of rows goes to a ``sink`` (a
:class:`~rmp_pin.trial_writer.TrialWriter`) or into the returned trial: memory does not
grow with a streamed trial's length, and the trial does not depend on the chunk size. The
sampling and the loop run with one BLAS thread (``threadpoolctl``). It is deterministic:
the same inputs give byte-identical outputs.

When every part of the loop is stock — the compiled route, a shipped VMC controller, no
detector or a shipped MII detector — each chunk runs in the loop's compiled twin
(:mod:`rmp_pin.dynamics.loop_twin`, issue #17): the same steps in the same order, the same
rows and events bit for bit, ~2.5× faster.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from threadpoolctl import threadpool_limits

from rmp_pin.balance import centre_of_pressure
from rmp_pin.controller import Command, Controller
from rmp_pin.dynamics.integrators import Integrator, Rk4
from rmp_pin.dynamics.kernel import available, compiled_dynamics, python_route_notice
from rmp_pin.dynamics.loop_twin import loop_twin
from rmp_pin.dynamics.routes import (
    CompiledDynamicsRoute,
    Disturbance,
    DynamicsRoute,
    PythonDynamicsRoute,
)
from rmp_pin.exceptions import ParameterError, SimulationError
from rmp_pin.mii import Event, MiiDetector, StepInfo, events_frame
from rmp_pin.motion.deck_motion import DeckMotion
from rmp_pin.motion.deck_sampler import DeckSampler
from rmp_pin.person.model import NV_PERSON, RmpModel
from rmp_pin.recorder import TimeseriesRecorder
from rmp_pin.recovery import (
    Recovery,
    RecoveryTracker,
    carry_state_across_step,
    make_recovery,
    stepped_deck_motion,
)
from rmp_pin.trial import Trial
from rmp_pin.trial_writer import concatenate

#: Index of the normal force in a wrench ``[force, torque]`` in the foot frame.
FORCE_Z = 2

#: Control periods between two ``progress`` calls.
PROGRESS_EVERY = 100

DEFAULT_CHUNK_TICKS = 2**15
"""Control instants per chunk of a trial (:attr:`SimulationSettings.chunk_ticks`)."""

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
            An install without the kernel (no C++ compiler) runs the Python route and
            says so once (:func:`rmp_pin.dynamics.kernel.python_route_notice`); a
            trial's metadata says which ran (``settings.dynamics_used``).
        chunk_ticks: Control instants per chunk (default 32 768, 327.68 s at 100 Hz): the
            deck is sampled and the rows handed on a chunk at a time, so that memory does
            not grow with the trial. The trial does not depend on it (the deck samples
            of a chunk equal the whole grid's); a trial written to a folder has one
            Parquet row group per chunk. Not in :meth:`describe` for that reason.
    """

    control_period_s: float = 0.01
    integrator: Integrator = field(default_factory=lambda: Rk4(step_s=0.01))
    dynamics: str = "compiled"
    chunk_ticks: int = DEFAULT_CHUNK_TICKS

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

        if isinstance(self.chunk_ticks, bool) or not (
            isinstance(self.chunk_ticks, int) and self.chunk_ticks >= 1
        ):
            raise ParameterError(
                "chunk_ticks", self.chunk_ticks, "an integer >= 1", "SimulationSettings"
            )

    def describe(self) -> dict[str, object]:
        """JSON-serialisable description (the trial's settings, not ``chunk_ticks``)."""
        return {
            "control_period_s": self.control_period_s,
            "integrator": self.integrator.describe(),
            "dynamics": self.dynamics,
        }


def _dynamics_route(
    rmp: RmpModel,
    sampler: DeckSampler,
    settings: SimulationSettings,
    disturbance: Disturbance | None,
) -> DynamicsRoute:
    """The compiled route when the settings allow it (see :class:`SimulationSettings`).

    Without the kernel (an install without a C++ compiler) the Python route, with a
    one-line notice (:func:`~rmp_pin.dynamics.kernel.python_route_notice`).
    """
    integrator, period = settings.integrator, settings.control_period_s
    if settings.dynamics == "compiled" and isinstance(integrator, Rk4) and disturbance is None:
        if not available():  # installed without a C++ compiler: say so, run in Python
            python_route_notice()
            return PythonDynamicsRoute(rmp, sampler, period, integrator, disturbance)
        return CompiledDynamicsRoute(
            rmp, sampler, period, compiled_dynamics(rmp), integrator.steps_for(period)
        )
    return PythonDynamicsRoute(rmp, sampler, period, integrator, disturbance)


def _rk4_steps(settings: SimulationSettings) -> int | None:
    """RK4 steps per control period, or ``None`` for an adaptive integrator."""
    integrator = settings.integrator
    if isinstance(integrator, Rk4):
        return integrator.steps_for(settings.control_period_s)
    return None


def _checked_tau(command: Command, controller: Controller, t: float) -> NDArray[np.float64]:
    """The command's joint torques, refused unless ``NV_PERSON`` finite values."""
    tau = np.asarray(command.tau, dtype=float)
    # A sum is finite only if every entry is (or it overflowed: absurd anyway).
    if tau.shape != (NV_PERSON,) or not math.isfinite(sum(tau.tolist())):
        raise SimulationError(
            f"controller {controller.name!r} returned tau={tau!r} "
            f"at t = {t:.3f} s: expected {NV_PERSON} finite values"
        )
    return tau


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
    disturbance: Disturbance | None = None,
    progress: Callable[[int], None] | None = None,
    sink: Callable[[pd.DataFrame], None] | None = None,
    recovery: Recovery | str | None = None,
) -> Trial:
    """Simulate one trial.

    Memory does not grow with the trial's length when its rows go to a ``sink``: the deck
    is sampled, and the rows recorded, a chunk of :attr:`SimulationSettings.chunk_ticks`
    control instants at a time; only the detector's state and the events are kept.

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
        disturbance: Optional extra generalised force ``f(t) -> (NV_PERSON,)`` added to the
            command while integrating (pushes, tests); it runs the Python dynamics.
        progress: Called with the number of control periods done since the last call.
        sink: Called with each chunk of time-series rows, in order (a
            :class:`~rmp_pin.trial_writer.TrialWriter`, which writes them to a folder);
            ``None`` keeps them in the returned trial.
        recovery: What the person does after an MII (:mod:`rmp_pin.recovery`):
            ``"reset"`` (default, the thesis's), ``"step"``, or the settings
            (:class:`~rmp_pin.recovery.ResetRecovery`, :class:`~rmp_pin.recovery.StepRecovery`).
            Used with a ``detector`` only.

    Returns:
        The :class:`~rmp_pin.trial.Trial` (time series, events, metadata); with a ``sink``
        its time series is empty (the columns of the first chunk, no rows).
    """
    rmp = rmp or RmpModel()
    settings = settings or SimulationSettings()
    recovery_settings = make_recovery(recovery)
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

    def route_on_deck(deck: DeckMotion) -> DynamicsRoute:
        sampler = DeckSampler(deck, t0, period, n_ticks, _rk4_steps(settings))
        return _dynamics_route(rmp, sampler, settings, disturbance)

    route = route_on_deck(deck_motion)

    q_upright = rmp.neutral_person_configuration()
    if initial_state is None:
        q, v = q_upright.copy(), np.zeros(NV_PERSON)
    else:
        q, v = np.array(initial_state[0], float), np.array(initial_state[1], float)
    controller.reset()
    if detector is not None:
        detector.reset()
    tracker = RecoveryTracker(recovery_settings, rmp.parameters)

    # Issue #17: the compiled twin of this loop when every part of it is stock (the
    # compiled route, a stock VMC controller and MII detector); else None: Python loop.
    # The twin knows the default recovery only (issue #16's options run the Python loop);
    # the tracker then replays each chunk's rows for the MIIs' ends.
    twin = loop_twin(route, controller, detector) if recovery_settings.is_default else None
    chunk_ticks = settings.chunk_ticks
    recorder = TimeseriesRecorder(min(chunk_ticks, n_ticks + 1))
    frames: list[pd.DataFrame] = []
    try:
        # Every matrix here is tiny (9×9): a multi-threaded BLAS only adds synchronisation
        # (one BLAS thread makes a trial ~1.6× faster on 2 cores).
        with threadpool_limits(limits=1, user_api="blas"):
            for first in range(0, n_ticks + 1, chunk_ticks):
                stop = min(first + chunk_ticks, n_ticks + 1)
                # The chunk's last period integrates up to the next chunk's first tick.
                route.load(first, min(stop, n_ticks))
                ticks = range(first, stop)
                twin_events: list[Event] = []
                if twin is not None:  # issue #17: the chunk in the twin; the loop below idle
                    q, v = twin.run(
                        first,
                        stop,
                        n_ticks,
                        t0,
                        q,
                        v,
                        q_upright,
                        twin_events,
                        progress,
                        PROGRESS_EVERY,
                    )
                    ticks = range(0)
                for k in ticks:
                    t = t0 + k * period
                    observation = route.observe(k, t, q, v)
                    com, icp = observation.com, observation.capture_point_in_foot
                    command: Command = controller.step(observation, period)
                    tau = _checked_tau(command, controller, t)
                    first_acceleration: NDArray[np.float64] | None
                    first_acceleration, wrench, q_deck = route.dynamics(k, t, q, v, tau)
                    cop = centre_of_pressure(wrench)
                    recorder.record(
                        command.strategy,
                        command.info,
                        time_s=(t,),
                        q_person=q,
                        v_person=v,
                        position_com_in_foot=com.position_com_in_foot,
                        velocity_com_in_foot=com.velocity_com_in_foot,
                        capture_point_in_foot=icp,
                        cop_in_foot=cop,
                        wrench_deck_on_foot=wrench,
                        tau=tau,
                        q_deck=q_deck,
                    )
                    if detector is not None:
                        info = StepInfo(
                            t,
                            q,
                            command.strategy,
                            icp,
                            com.position_com_in_foot,
                            cop,
                            float(wrench[FORCE_Z]),
                            observation.apparent_gravity_in_foot,
                        )
                        new_events, must_reset = detector.update(info)
                        # Recovery hook (issue #16, rmp_pin.recovery): the MIIs' ends,
                        # and with recovery="step" a step in place of the IP's reset.
                        was_away = tracker.foot_in_home != (0.0, 0.0)
                        must_reset, step = tracker.update(info, new_events, must_reset)
                        if step is not None or (must_reset and was_away):
                            route.clear()  # the foot's new place on the deck
                            route = route_on_deck(
                                stepped_deck_motion(deck_motion, tracker.foot_in_home)
                            )
                            route.load(k, min(stop, n_ticks))
                        if step is not None:
                            q, v = carry_state_across_step(rmp, q, v, step)
                        if must_reset:
                            q, v = q_upright.copy(), np.zeros(NV_PERSON)
                        if must_reset or step is not None:
                            controller.reset()
                            # The command computed for the fallen state must not drive
                            # the person put back upright (or on the new foot): the reset
                            # controller decides again from the new state (issue #16: it
                            # kicked the ankle at ~0.05 rad/s). The row recorded at t_k
                            # keeps the state before and its command.
                            command = controller.step(route.observe(k, t, q, v), period)
                            tau = _checked_tau(command, controller, t)
                            first_acceleration = None
                    if k == n_ticks:
                        break
                    q, v = route.advance(k, t, q, v, tau, first_acceleration)
                    if not math.isfinite(sum(q.tolist()) + sum(v.tolist())):
                        raise SimulationError(
                            f"the state became non-finite at t = {t + period:.3f} s; "
                            "try a smaller integrator step"
                        )
                    if progress is not None and (k + 1) % PROGRESS_EVERY == 0:
                        progress(PROGRESS_EVERY)
                if twin is None:
                    chunk = recorder.take()
                else:
                    chunk = twin.take()
                    tracker.replay(chunk, twin_events)
                if sink is None:
                    frames.append(chunk)
                else:
                    sink(chunk)
                    if not frames:  # the returned trial's columns, no rows
                        frames.append(chunk.iloc[:0].copy())
                del chunk  # not alive while the next chunk is recorded
    finally:
        route.clear()
    if twin is not None:
        twin.finish()
    if progress is not None:
        progress(n_ticks % PROGRESS_EVERY)
    metadata = {
        "model": model_name,
        "parameters": rmp.parameters.to_dict(),
        "controller": controller.describe(),
        "detector": detector.describe() if detector is not None else None,
        "deck": deck_motion.describe(),
        # What ran, beside what was asked: without the kernel "compiled" runs "python".
        "settings": {**settings.describe(), "dynamics_used": route.name},
        "start_s": t0,
        "duration_s": n_ticks * period,
        "requested_duration_s": duration_s,
    }
    if not recovery_settings.is_default:  # the default's metadata as before issue #16
        metadata["recovery"] = recovery_settings.describe()
    return Trial(concatenate(frames), events_frame(tracker.events, model_name), metadata)


__all__ = ["DYNAMICS_ROUTES", "SimulationSettings", "simulate"]
