"""The compiled twin of the default simulation loop (issue #17): a whole chunk in one call.

With the compiled dynamics route a control period cost ~80 µs, of which the four
``rnea`` + ``crba`` pairs are ~16 µs: the rest was the Python controller, observation,
recorder and MII detector (``benchmarks/README.md``). When a trial uses only stock parts —
the compiled route (:class:`~rmp_pin.dynamics.routes.CompiledDynamicsRoute`: fixed-step
RK4, no disturbance), a controller whose :meth:`~rmp_pin.controller.Controller.twin_parameters`
is not ``None`` (the shipped ICP/VMC controllers of ``controllers/vmc``, not a subclass)
and no detector or exactly :class:`~rmp_pin.mii.StrategySwitchDetector` or
:class:`~rmp_pin.mii.CapturePointExitDetector` — :func:`loop_twin` returns a
:class:`LoopTwin`, and :func:`rmp_pin.simulation.simulate` hands it each chunk: the
kernel's ``run_twin`` (``rmp_pin/dynamics/_kernel.cpp``) then does simulate()'s steps in
the same order (observation, command, recorded row, detector, reset, RK4) with the
twins of ``rmp_pin/dynamics/_twin.hpp``, written operation for operation after their
Python originals (same IEEE arithmetic, same libm calls, CPython's own ``hypot``), so a
trial's rows and events are the Python loop's bit for bit (``tests/rmp_pin/dynamics/
test_loop_twin.py``). Anything else runs the Python loop.

Each twin is checked against its Python class when it is first built for a set of
parameters (:func:`_check_controller`, :func:`_check_detector`: random observations and
step sequences, commands to 1e-12 and events exactly); a twin that disagrees is not used
(a warning is logged and the trial runs the Python loop).
"""

from __future__ import annotations

import copy
import logging
from collections.abc import Callable
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from rmp_pin.balance import EDGES, ComState
from rmp_pin.controller import STRATEGIES, Controller, Observation
from rmp_pin.dynamics import kernel as kernel_module
from rmp_pin.dynamics.routes import CompiledDynamicsRoute
from rmp_pin.exceptions import SimulationError
from rmp_pin.mii import (
    CapturePointExitDetector,
    Event,
    MiiDetector,
    StepInfo,
    StrategySwitchDetector,
)
from rmp_pin.motion.deck_motion import DeckState
from rmp_pin.person.model import NV_PERSON, RmpModel
from rmp_pin.person.parameters import RmpParameters
from rmp_pin.schema import EVENT_KINDS, INFO_PREFIX, STRATEGY_COLUMN, TIMESERIES_COLUMNS

_LOG = logging.getLogger(__name__)

INFO_KEYS = ("ankle_saturated", "cop_desired_x_m", "cop_desired_y_m", "cop_projected")
"""The stock VMC controllers' ``Command.info`` keys, in the twin's order (sorted, as the
recorder orders its ``info_*`` columns)."""

CHECK_STEPS = 64
"""Random observations (controller) and steps (detector) of a twin's check."""

_checked: dict[tuple[Any, ...], bool] = {}
"""Check results by twin parameters: a twin is checked once per process and set."""

Vector = NDArray[np.float64]


def _detector_parameters(detector: MiiDetector | None) -> dict[str, float] | None:
    """The detector twin's parameters, or ``None`` for a detector without a twin."""
    if type(detector) is StrategySwitchDetector:
        extra = {
            "strategy_switch": 1.0,
            "window_s": detector.window_s,
            "recovery_timeout_s": detector.recovery_timeout_s,
        }
    elif type(detector) is CapturePointExitDetector and detector.capture_point == "classic":
        # The deck-aware capture point (issue #16's option) has no twin.
        extra = {"strategy_switch": 0.0}
    else:
        return None
    p: RmpParameters = detector.parameters
    return {
        **p.support.edges(),
        "ankle_range_rad": p.ankle_range_rad,
        "leg_min_m": p.leg_range_m[0],
        "leg_max_m": p.leg_range_m[1],
        "hip_range_rad": p.hip_range_rad,
        **extra,
    }


def _random_configuration(rng: np.random.Generator, rmp: RmpModel) -> Vector:
    """A configuration around upright: ankles, leg and masses off, any hip rotation."""
    q = rmp.neutral_person_configuration()
    q[:2] += rng.uniform(-0.4, 0.4, size=2)
    q[2] += rng.uniform(-0.3, 0.3)
    hip = rng.normal(size=4) if rng.random() < 0.5 else np.array([0, 0, 0, 1.0])
    hip += rng.normal(scale=0.1, size=4)
    q[3:7] = hip / np.linalg.norm(hip)
    q[7:] += rng.uniform(-0.05, 0.05, size=3)
    return q


def _check_controller(controller: Controller, vmc: Any, rmp: RmpModel) -> str:
    """Where the twin's commands differ from ``controller``'s ("" if nowhere).

    A copy of ``controller`` and the twin step through the same random observations
    (ICP inside and outside the support, so that the ankle/hip strategy switches both
    ways); tau must agree to 1e-12 (relative to 1), strategy and info exactly.
    """
    rng = np.random.default_rng(17)
    python = copy.deepcopy(controller)
    python.reset()
    vmc.reset()
    for _ in range(CHECK_STEPS):
        q, v = _random_configuration(rng, rmp), rng.normal(size=NV_PERSON)
        com = np.array([*rng.uniform(-0.15, 0.15, size=2), rng.uniform(0.02, 1.1)])
        g_app = np.array([*rng.normal(scale=1.5, size=2), -rng.uniform(7.0, 12.0)])
        icp = rng.uniform(-0.25, 0.3, size=2)
        # The controller reads the state, COM, apparent gravity and ICP, not the deck.
        deck = DeckState(0.0, np.zeros(3), np.eye(3), np.zeros(6), np.zeros(6))
        com_state = ComState(com, rng.normal(size=3))
        observation = Observation(0.0, q, v, deck, com_state, g_app, icp, rmp)
        want = python.step(observation, 0.01)
        tau, strategy, info = vmc.step(q, v, tuple(com), tuple(g_app), icp[0], icp[1])
        error = float(np.max(np.abs(np.asarray(tau) - want.tau)))
        if not error <= 1e-12 * max(1.0, float(np.max(np.abs(want.tau)))):
            return f"tau differs by {error:.2e}"
        if STRATEGIES[strategy] != want.strategy:
            return f"strategy {STRATEGIES[strategy]!r} instead of {want.strategy!r}"
        if tuple(sorted(want.info)) != INFO_KEYS or [want.info[k] for k in INFO_KEYS] != list(
            info
        ):
            return f"info {dict(zip(INFO_KEYS, info, strict=True))} instead of {want.info}"
    return ""


def _as_events(twin_events: list[Any]) -> list[Event]:
    """The kernel's events as :class:`~rmp_pin.mii.Event` rows."""
    return [
        Event(
            e.time_s,
            EVENT_KINDS[e.kind],
            EDGES[e.edge - 1] if e.edge else "",
            np.array([e.icp_x, e.icp_y]),
            np.array([e.cop_x, e.cop_y]),
        )
        for e in twin_events
    ]


def _same_events(got: list[Event], want: list[Event]) -> bool:
    return len(got) == len(want) and all(
        (g.time_s, g.kind, g.edge) == (w.time_s, w.kind, w.edge)
        and np.array_equal(g.icp_in_foot, w.icp_in_foot, equal_nan=True)
        and np.array_equal(g.cop_in_foot, w.cop_in_foot, equal_nan=True)
        for g, w in zip(got, want, strict=True)
    )


def _check_detector(detector: MiiDetector, twin: Any, rmp: RmpModel) -> str:
    """Where the twin's events differ from ``detector``'s on a random walk ("" if nowhere).

    Times advance by 0.01 s with jumps past the window and the recovery timeout; the
    strategy, ICP, COM, COP and normal force are drawn so that MIIs, re-arming, falls
    (joint limits, an unloaded foot, timeouts) and resets all occur.
    """
    rng = np.random.default_rng(1717)
    python = copy.deepcopy(detector)
    python.reset()
    twin.reset()
    t = 0.0
    for _ in range(4 * CHECK_STEPS):
        t += 0.01 if rng.random() < 0.7 else float(rng.choice([2.5, 5.0, 12.0, 25.0]))
        q = (
            _random_configuration(rng, rmp)
            if rng.random() < 0.3
            else rmp.neutral_person_configuration()
        )
        strategy = STRATEGIES[int(rng.integers(1, 3))]
        icp = rng.uniform(-0.3, 0.35, size=2)
        com = np.array([*rng.uniform(-0.15, 0.15, size=2), 0.9])
        cop = np.array([np.nan, np.nan]) if rng.random() < 0.1 else rng.uniform(-0.1, 0.2, size=2)
        force = float(rng.choice([-1.0, 0.0, 700.0, 800.0]))
        want, want_reset = python.update(StepInfo(t, q, strategy, icp, com, cop, force))
        got, got_reset = twin.update(t, q, STRATEGIES.index(strategy), icp, com, cop, force)
        if got_reset != want_reset or not _same_events(_as_events(got), want):
            return f"at t = {t:.2f} s: {_as_events(got)} instead of {want}"
    return ""


def _checked_twin(key: tuple[Any, ...], check: Callable[[], str], what: str) -> bool:
    """Whether the twin named by ``key`` passed its check (run once per process)."""
    passed = _checked.get(key)
    if passed is None:
        problem = check()
        passed = _checked[key] = not problem
        if problem:
            _LOG.warning(
                "rmp-pin: the compiled twin of %s differs from it (%s): the Python loop runs",
                what,
                problem,
            )
    return passed


class LoopTwin:
    """The compiled default loop of one trial (see the module docstring).

    Args:
        route: The trial's compiled dynamics route (its kernel and deck sampler).
        controller: The Python controller the twin stands for (its state is kept in step).
        vmc: The controller's twin (``_rmp_pin_kernel.VmcTwin``).
        detector: The Python detector, or ``None``.
        detector_twin: Its twin (``_rmp_pin_kernel.DetectorTwin``), or ``None``.
    """

    def __init__(
        self,
        route: CompiledDynamicsRoute,
        controller: Controller,
        vmc: Any,
        detector: MiiDetector | None,
        detector_twin: Any,
    ) -> None:
        self.route = route
        self.controller = controller
        self.vmc = vmc
        self.detector = detector
        self.detector_twin = detector_twin
        self._rows: Vector = np.empty((0, kernel_module.twin_columns()))
        vmc.reset()
        if detector_twin is not None:
            detector_twin.reset()

    def run(
        self,
        first: int,
        stop: int,
        n_ticks: int,
        t0: float,
        q: Vector,
        v: Vector,
        q_upright: Vector,
        events: list[Event],
        progress: Callable[[int], None] | None,
        progress_every: int,
    ) -> tuple[Vector, Vector]:
        """simulate()'s loop over ticks ``first … stop − 1`` of the loaded span.

        Appends the events; keeps the rows for :meth:`take`; calls ``progress`` every
        ``progress_every`` periods as the Python loop does. Returns the state after.
        """
        route, sampler = self.route, self.route.sampler
        r2 = np.ascontiguousarray(sampler.rotation[:, 2, :])
        self._rows = np.empty((stop - first, kernel_module.twin_columns()))
        gravity = route.rmp.parameters.gravity_mps2
        k = first
        while k < stop:
            # Pieces that end where the Python loop reports progress (one piece if none).
            end = (
                stop if progress is None else min(stop, (k // progress_every + 1) * progress_every)
            )
            q, v, twin_events, status, tick, tau = route.kernel.run_twin(
                self.vmc,
                self.detector_twin,
                r2,
                self._rows,
                first,
                k,
                end,
                n_ticks,
                t0,
                route.period,
                sampler.stride,
                sampler.first_sample,
                route.n_sub,
                gravity,
                q_upright,
                q,
                v,
            )
            events.extend(_as_events(twin_events))
            t = t0 + tick * route.period
            if status == 1:
                raise SimulationError(
                    f"controller {self.controller.name!r} returned tau={np.asarray(tau)!r} "
                    f"at t = {t:.3f} s: expected {NV_PERSON} finite values"
                )
            if status == 2:
                raise SimulationError(
                    f"the state became non-finite at t = {t + route.period:.3f} s; "
                    "try a smaller integrator step"
                )
            if progress is not None and end % progress_every == 0 and end - 1 < n_ticks:
                progress(progress_every)
            k = end
        return q, v

    def take(self) -> pd.DataFrame:
        """The rows of the last :meth:`run`, as the recorder's DataFrame (same schema)."""
        rows, n = self._rows, len(TIMESERIES_COLUMNS)
        frame = pd.DataFrame(rows[:, :n], columns=list(TIMESERIES_COLUMNS))
        codes = rows[:, n].astype(np.intp)
        frame[STRATEGY_COLUMN] = pd.Series(
            np.asarray(STRATEGIES, dtype=object)[codes], dtype="string"
        )
        for j, key in enumerate(INFO_KEYS):
            frame[INFO_PREFIX + key] = pd.Series(rows[:, n + 1 + j], dtype="float64")
        self._rows = np.empty((0, rows.shape[1]))
        return frame

    def finish(self) -> None:
        """Leave the Python controller and detector in the twins' final state."""
        if hasattr(self.controller, "lunging"):
            self.controller.lunging = self.vmc.lunging
        if isinstance(self.detector, StrategySwitchDetector):
            has_last, last_s, armed = self.detector_twin.state()
            self.detector._last_mii_s = last_s if has_last else None
            self.detector._armed = armed


def loop_twin(
    route: object, controller: Controller, detector: MiiDetector | None
) -> LoopTwin | None:
    """The compiled twin of this trial's loop, or ``None`` when something is not stock.

    Args:
        route: The trial's dynamics route (only the compiled one has a twin).
        controller: Its controller (a twin if :meth:`Controller.twin_parameters` gives one).
        detector: Its detector (``None``, or one of the two stock MII detectors).
    """
    if not isinstance(route, CompiledDynamicsRoute):
        return None
    parameters = controller.twin_parameters()
    detector_parameters = _detector_parameters(detector)
    if parameters is None or (detector is not None and detector_parameters is None):
        return None
    kernel = kernel_module.twin_module()
    vmc = kernel.VmcTwin(parameters)
    key: tuple[Any, ...] = ("vmc", type(controller).__name__, tuple(sorted(parameters.items())))
    if not _checked_twin(
        key, lambda: _check_controller(controller, vmc, route.rmp), controller.name
    ):
        return None
    detector_twin = None
    if detector is not None and detector_parameters is not None:
        detector_twin = kernel.DetectorTwin(detector_parameters)
        key = ("detector", tuple(sorted(detector_parameters.items())))
        if not _checked_twin(
            key,
            lambda: _check_detector(detector, detector_twin, route.rmp),
            type(detector).__name__,
        ):
            return None
    return LoopTwin(route, controller, vmc, detector, detector_twin)


__all__ = ["CHECK_STEPS", "INFO_KEYS", "LoopTwin", "loop_twin"]
