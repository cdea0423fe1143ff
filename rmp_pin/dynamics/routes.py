"""The two routes of the simulation loop's dynamics, behind one interface.

Per control tick ``k`` the loop (:func:`rmp_pin.simulation.simulate`) asks a
:class:`DynamicsRoute` for

1. the observation at ``t_k`` (:meth:`~DynamicsRoute.observe`: deck state and COM);
2. the recorded row's dynamics under the held command (:meth:`~DynamicsRoute.dynamics`:
   the person's acceleration, the deck's wrench on the foot, the deck's pose);
3. the state at ``t_{k+1}`` (:meth:`~DynamicsRoute.advance`), the command held.

:class:`CompiledDynamicsRoute` does each in one call to the compiled kernel
(:mod:`rmp_pin.dynamics.kernel`) on the deck samples of the loaded span;
:class:`PythonDynamicsRoute` in Python (:mod:`rmp_pin.dynamics.deck_dynamics`, any
:class:`~rmp_pin.dynamics.integrators.Integrator`), and it alone adds a ``disturbance``
force. Both read the deck from one :class:`~rmp_pin.motion.deck_sampler.DeckSampler`;
:meth:`~DynamicsRoute.load` samples a span of ticks.
"""

from __future__ import annotations

import abc
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from rmp_pin.controller import Observation
from rmp_pin.dynamics.deck_dynamics import forward_dynamics_full, person_acceleration_full
from rmp_pin.dynamics.integrators import Integrator
from rmp_pin.dynamics.kernel import CompiledDynamics
from rmp_pin.motion.deck_sampler import DeckSampler
from rmp_pin.person.model import NQ_DECK, NQ_PERSON, NV_DECK, NV_PERSON, RmpModel

Vector = NDArray[np.float64]
Disturbance = Callable[[float], Vector]
"""An extra generalised force on the person ``f(t) -> (NV_PERSON,)`` [N·m, N]."""


class DynamicsRoute(abc.ABC):
    """How the loop observes, records and integrates the person on the deck (abstract).

    Args:
        rmp: The model.
        sampler: The deck samples (spans loaded by :meth:`load`).
        period: Control period [s].
    """

    #: The route's name in a trial's metadata (``settings.dynamics_used``).
    name: str = "route"

    def __init__(self, rmp: RmpModel, sampler: DeckSampler, period: float) -> None:
        self.rmp = rmp
        self.sampler = sampler
        self.period = period

    def load(self, first_tick: int, last_tick: int) -> None:
        """Sample the deck for ticks ``first_tick … last_tick`` (the loop's next span)."""
        self.sampler.load(first_tick, last_tick)

    def clear(self) -> None:
        """Drop the deck samples (the end of a trial)."""
        self.sampler.clear()

    @abc.abstractmethod
    def observe(self, k: int, t: float, q: Vector, v: Vector) -> Observation:
        """The observation at tick ``k`` (time ``t`` [s]) in state ``(q, v)``."""

    @abc.abstractmethod
    def dynamics(
        self, k: int, t: float, q: Vector, v: Vector, tau: Vector
    ) -> tuple[Vector, Vector, Vector]:
        """``(acceleration, wrench_deck_on_foot, q_deck)`` at tick ``k`` under ``tau``.

        The person's acceleration (NV_PERSON), the deck's wrench on the foot (foot frame,
        about its origin, ``[force, torque]``) and the deck's configuration (7).
        """

    @abc.abstractmethod
    def advance(
        self,
        k: int,
        t: float,
        q: Vector,
        v: Vector,
        tau: Vector,
        first_acceleration: Vector | None,
    ) -> tuple[Vector, Vector]:
        """The state at tick ``k + 1``, ``tau`` held over the period.

        ``first_acceleration`` is :meth:`dynamics`'s at ``(k, q, v)`` if still valid.
        """


class PythonDynamicsRoute(DynamicsRoute):
    """The dynamics in Python, with any integrator and an optional disturbance.

    Args:
        rmp: The model.
        sampler: The deck samples.
        period: Control period [s].
        integrator: Between control instants.
        disturbance: Extra generalised force added to the command, or ``None``.
    """

    name = "python"

    def __init__(
        self,
        rmp: RmpModel,
        sampler: DeckSampler,
        period: float,
        integrator: Integrator,
        disturbance: Disturbance | None,
    ) -> None:
        super().__init__(rmp, sampler, period)
        self.integrator = integrator
        self.disturbance = disturbance
        self._tau = np.zeros(NV_PERSON)
        # Whole-model q and v, refilled at each evaluation (the dynamics reads them at once).
        self._q_full = np.empty(NQ_DECK + NQ_PERSON)
        self._v_full = np.empty(NV_DECK + NV_PERSON)

    def _applied(self, t: float) -> Vector:
        """The held command plus the disturbance at ``t``."""
        return self._tau if self.disturbance is None else self._tau + self.disturbance(t)

    def _full_state(self, t: float, q: Vector, v: Vector) -> tuple[Vector, Vector, Vector]:
        """``(q, v, a_deck)`` of the whole model at ``t`` (``q``, ``v``: reused buffers)."""
        q_deck, v_deck, a_deck = self.sampler.deck_at_time(t)
        q_full, v_full = self._q_full, self._v_full
        q_full[:NQ_DECK] = q_deck
        q_full[NQ_DECK:] = q
        v_full[:NV_DECK] = v_deck
        v_full[NV_DECK:] = v
        return q_full, v_full, a_deck

    def _acceleration(self, t: float, q: Vector, v: Vector) -> Vector:
        q_full, v_full, a_deck = self._full_state(t, q, v)
        return person_acceleration_full(self.rmp, q_full, v_full, a_deck, self._applied(t))

    def observe(self, k: int, t: float, q: Vector, v: Vector) -> Observation:
        """The deck state at ``t``; the COM from :func:`~rmp_pin.balance.com_in_foot`."""
        return Observation.of_state(self.rmp, self.sampler.state(t), q, v, t)

    def dynamics(
        self, k: int, t: float, q: Vector, v: Vector, tau: Vector
    ) -> tuple[Vector, Vector, Vector]:
        """:func:`~rmp_pin.dynamics.deck_dynamics.forward_dynamics_full` at ``t``."""
        self._tau = tau
        q_full, v_full, a_deck = self._full_state(t, q, v)
        dyn = forward_dynamics_full(self.rmp, q_full, v_full, a_deck, self._applied(t))
        return dyn.acceleration, dyn.wrench_deck_on_foot, q_full[:NQ_DECK].copy()

    def advance(
        self,
        k: int,
        t: float,
        q: Vector,
        v: Vector,
        tau: Vector,
        first_acceleration: Vector | None,
    ) -> tuple[Vector, Vector]:
        """One control period of the integrator."""
        self._tau = tau
        return self.integrator.advance(
            self.rmp, self._acceleration, t, q, v, self.period, first_acceleration
        )


class CompiledDynamicsRoute(DynamicsRoute):
    """The dynamics and fixed-step RK4 in the compiled kernel, on the loaded span's samples.

    Args:
        rmp: The model.
        sampler: The deck samples (on the RK4 half-step grid).
        period: Control period [s].
        kernel: The model's kernel (:func:`~rmp_pin.dynamics.kernel.compiled_dynamics`).
        rk4_steps_per_period: RK4 steps per control period.
    """

    name = "compiled"

    def __init__(
        self,
        rmp: RmpModel,
        sampler: DeckSampler,
        period: float,
        kernel: CompiledDynamics,
        rk4_steps_per_period: int,
    ) -> None:
        super().__init__(rmp, sampler, period)
        self.kernel = kernel
        self.n_sub = rk4_steps_per_period
        self.step_s = period / rk4_steps_per_period

    def load(self, first_tick: int, last_tick: int) -> None:
        """Sample the span and hand it to the kernel (whose sample indices are the span's)."""
        self.kernel.clear_deck()
        super().load(first_tick, last_tick)
        self.kernel.set_deck(self.sampler.q, self.sampler.v, self.sampler.a)

    def clear(self) -> None:
        """Drop the samples here and in the kernel."""
        super().clear()
        self.kernel.clear_deck()

    def observe(self, k: int, t: float, q: Vector, v: Vector) -> Observation:
        """The deck sample of tick ``k``; the COM from the kernel."""
        state = self.sampler.state_at_row(self.sampler.row_of_tick(k))
        return Observation.of_state(self.rmp, state, q, v, t, self.kernel.com(q, v))

    def dynamics(
        self, k: int, t: float, q: Vector, v: Vector, tau: Vector
    ) -> tuple[Vector, Vector, Vector]:
        """The kernel's dynamics at tick ``k``'s sample."""
        row = self.sampler.row_of_tick(k)
        acceleration, wrench = self.kernel.dynamics(row, q, v, tau)
        return acceleration, wrench, self.sampler.q[row]

    def advance(
        self,
        k: int,
        t: float,
        q: Vector,
        v: Vector,
        tau: Vector,
        first_acceleration: Vector | None,
    ) -> tuple[Vector, Vector]:
        """The kernel's RK4 steps from tick ``k``'s sample."""
        row = self.sampler.row_of_tick(k)
        return self.kernel.rk4(row, self.n_sub, self.step_s, q, v, tau, first_acceleration)


__all__ = [
    "CompiledDynamicsRoute",
    "Disturbance",
    "DynamicsRoute",
    "PythonDynamicsRoute",
]
