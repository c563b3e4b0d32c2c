"""The simulator's pure core loop: the plant stepped through its protocol, actuator limits, command
hold and failsafe, the lockstep barrier and timing statistics, on integer-ns time.  No ROS import:
everything the simulator node does is runnable and testable here and in the modules beside it (list
below); the node (:mod:`flight_sim.nodes.simulator_node`) only converts messages and reports.

Time
----
Simulation time is kept as an **integer number of nanoseconds** (``t_ns``), so a frame stamp
``t_k = k * frame_ns`` is exact and two lockstep runs produce bit-identical stamps; ``t_s`` is the
float view handed to the plant.  One *frame* is ``publish_every`` integration steps: the state is
published, and in lockstep the barrier is taken, once per frame.

Commands
--------
A command is a set of ``(channel, value)`` pairs with a stamp (the sim time of the state it
answers) and a source (the answering controller's name).  Channels are the plant's ``INPUT_NAMES``
(fixed wing: ``elevator`` [rad], ``aileron`` [rad], ``rudder`` [rad], ``throttle`` [-, 0..1];
quadrotor: ``rotor_0..3`` in the plant's unit).  Values are held (zero-order hold) until the next
command of that channel.  Applied value = ``clip(held, min, max)``; a channel whose last command is
older than ``command_timeout_s`` of **sim time** falls back to its neutral (trim) value and is
reported as in failsafe until a fresh command arrives (recovery).  Channels never commanded stay at
neutral and are not in failsafe.

Stamp rules
-----------
* lockstep: only a command stamped with the **current** frame counts; an older stamp is dropped
  (``stale``); a stamp later than the current frame is a protocol error (``future``), dropped.
* realtime: a command answers some earlier state, so any stamp ``<= t`` is accepted unless it is
  older than the channel's last accepted stamp (out of order → ``stale``); a stamp ``> t`` is
  ``future``.

Lockstep barrier
----------------
:class:`flight_sim.lockstep.LockstepBarrier`: every due, live participant answers each frame; a
silent one times out by name and rejoins when it answers again.

Modules
-------
This module holds the :class:`Simulation` loop only; its parts live beside it: limits
(:mod:`flight_sim.limits`), command records (:mod:`flight_sim.commands`), lockstep
(:mod:`flight_sim.lockstep`), timing statistics (:mod:`flight_sim.timing`), outputs
(:mod:`flight_sim.outputs`), initial condition and settings (:mod:`flight_sim.initial_condition`,
:mod:`flight_sim.simulator_settings`), the builder from a vehicle file
(:mod:`flight_sim.sim_builder`) and the halt / stop / catch-up rules
(:mod:`flight_sim.run_control`).  The plant is used only through the
:class:`flight_sim.plant.Plant` protocol.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np
import numpy.typing as npt

from flight_sim.commands import (
    ACCEPTED,
    DUPLICATE_CHANNEL,
    FUTURE,
    NOT_FINITE,
    STALE,
    UNKNOWN_CHANNEL,
    ChannelState,
    RejectionCounts,
)
from flight_sim.limits import ChannelLimits, unbounded_limits
from flight_sim.lockstep import NEXT_DUE_ENTRY, LockstepBarrier, Participant
from flight_sim.plant import Plant
from flight_sim.simtime import NS_PER_S, ns_from_s
from flight_sim.simulator_declarations import SIMULATOR
from flight_sim.timing import RollingStats, TickStats

__all__ = ["Simulation"]


class Simulation:
    """Plant + RK4 + command hold/limits/failsafe + lockstep barrier, on integer-ns sim time.

    Parameters
    ----------
    plant : flight_sim.plant.Plant
        Used through the protocol only: ``STATE_NAMES``, ``INPUT_NAMES``, ``step`` (one RK4 step
        with the quaternion renormalisation, compiled where the plant has a kernel) and
        ``specific_force_frd_mps2``.
    x0 : array (n,)
        Initial state (also the reset state).
    limits : sequence of flight_sim.limits.ChannelLimits, optional
        One per plant input, in ``INPUT_NAMES`` order; default ``[-inf, inf]`` with neutral =
        ``u0``.
    u0 : array (m,), optional
        Neutral/trim inputs, used when ``limits`` is not given (default zeros).
    rate_hz : float
        Integration rate [Hz] (dt = 1/rate_hz, rounded to whole ns).
    publish_every : int
        Integration steps per frame (state publication and lockstep barrier).
    mode : "lockstep" | "realtime"
    command_timeout_s : float
        Sim-time age after which a commanded channel falls back to neutral [s].
    participants : sequence of Participant
        Lockstep participants (ignored in realtime for waiting, still used to name sources).
    """

    def __init__(
        self,
        plant: Plant,
        x0: npt.ArrayLike,
        *,
        limits: Iterable[ChannelLimits] | None = None,
        u0: npt.ArrayLike | None = None,
        rate_hz: float = 100.0,
        publish_every: int = 1,
        mode: str = "lockstep",
        command_timeout_s: float = 0.5,
        participants: Iterable[Participant] = (),
    ) -> None:
        for name, value in (
            ("mode", mode),
            ("rate_hz", rate_hz),
            ("publish_every", publish_every),
            ("command_timeout_s", command_timeout_s),
        ):
            SIMULATOR[name].check(value)  # the declared limits (flight_sim.simulator_declarations)
        self.plant = plant
        self.input_names = tuple(plant.INPUT_NAMES)
        m = len(self.input_names)
        x0 = np.array(x0, dtype=float)
        n = len(plant.STATE_NAMES)
        if x0.shape != (n,) or not np.all(np.isfinite(x0)):
            raise ValueError(
                f"x0 must be {n} finite numbers ({', '.join(plant.STATE_NAMES)}), got shape "
                f"{x0.shape}"
            )
        if limits is None:
            u0_arr = np.zeros(m) if u0 is None else np.asarray(u0, dtype=float)
            if u0_arr.shape != (m,):
                raise ValueError(f"u0 must have {m} entries ({', '.join(self.input_names)})")
            limits = unbounded_limits(self.input_names, list(u0_arr))
        limits = tuple(limits)
        if tuple(lim.name for lim in limits) != self.input_names:
            raise ValueError(
                f"limits must name the plant inputs in order: {', '.join(self.input_names)}"
            )
        self.limits = limits
        self._index = {name: i for i, name in enumerate(self.input_names)}
        self._lo = np.array([lim.min_value for lim in limits])
        self._hi = np.array([lim.max_value for lim in limits])
        self._neutral = np.clip(np.array([lim.neutral for lim in limits]), self._lo, self._hi)
        self.mode = mode
        self.dt_ns = max(1, int(round(NS_PER_S / rate_hz)))
        self.dt_s = self.dt_ns / NS_PER_S
        self.publish_every = int(publish_every)
        self.frame_ns = self.dt_ns * self.publish_every
        self.command_timeout_ns = ns_from_s(command_timeout_s)
        self.barrier = LockstepBarrier(participants)
        self.x0 = x0.copy()
        self.x = x0.copy()
        self.u_applied = self._neutral.copy()
        self.channels = [ChannelState(float(v)) for v in self._neutral]
        self.t_ns = 0
        self.step_index = 0
        self.rejections = RejectionCounts()
        self.latency = RollingStats()
        self.ticks = TickStats()
        self._publish_wall: dict[int, float] = {}
        self.reset()

    # ------------------------------------------------------------------ time and state
    @property
    def t_s(self) -> float:
        """Sim time [s]."""
        return self.t_ns / NS_PER_S

    @property
    def frame_index(self) -> int:
        return self.step_index // self.publish_every

    def reset(self, x0: npt.ArrayLike | None = None, neutral: npt.ArrayLike | None = None) -> None:
        """Back to t = 0 at ``x0`` (default: the stored initial state); clears commands and
        statistics.

        ``neutral`` (array (m,)) replaces the neutral/trim inputs (re-trim).  Validates before
        changing.
        """
        x0_arr = neutral_arr = None
        if x0 is not None:
            x0_arr = np.array(x0, dtype=float)
            if x0_arr.shape != self.x0.shape or not np.all(np.isfinite(x0_arr)):
                raise ValueError(f"x0 must be {self.x0.size} finite numbers")
        if neutral is not None:
            neutral_arr = np.array(neutral, dtype=float)
            if neutral_arr.shape != self._neutral.shape or not np.all(np.isfinite(neutral_arr)):
                raise ValueError(f"neutral must be {self._neutral.size} finite numbers")
        if x0_arr is not None:
            self.x0 = x0_arr
        if neutral_arr is not None:
            self._neutral = np.clip(neutral_arr, self._lo, self._hi)
        self.x[:] = self.x0
        self.t_ns = 0
        self.step_index = 0
        for ch, v in zip(self.channels, self._neutral, strict=True):
            ch.value, ch.stamp_ns, ch.source, ch.failsafe = float(v), -1, "", False
        self.u_applied[:] = self._neutral
        self.rejections = RejectionCounts()
        self.latency.reset()
        self.ticks = TickStats()
        self._publish_wall = {}
        self.barrier = LockstepBarrier(self.barrier.participants)
        self.barrier.open(0, 0)

    @property
    def neutral(self) -> npt.NDArray[np.float64]:
        """Neutral/trim inputs (m,), after clipping to the limits."""
        return self._neutral.copy()

    # ------------------------------------------------------------------ commands
    def command(
        self,
        source: str,
        names: Iterable[str],
        values: Iterable[float],
        stamp_ns: int,
        wall_s: float | None = None,
    ) -> str:
        """Accept a command message.

        Parameters
        ----------
        source : str
            Name of the answering controller (JointState ``header.frame_id`` on the ROS side).
        names : sequence of str
            Channel names, any subset of the plant inputs (may be empty: a pure lockstep answer).
            A lockstep participant may add :data:`flight_sim.lockstep.NEXT_DUE_ENTRY`, whose value
            is the stamp [ns] of the next frame it will answer (frames before it do not wait for
            it; :mod:`flight_sim.lockstep`, "Deferring"); from anyone else it is an unknown
            channel.
        values : sequence of float
            One value per name, unit of the channel.
        stamp_ns : int
            Sim time of the state this command answers [ns].
        wall_s : float, optional
            Wall-clock receive time [s]; with :meth:`mark_published` gives state→command latency.

        Returns
        -------
        str
            ACCEPTED, STALE, FUTURE, UNKNOWN_CHANNEL, NOT_FINITE or DUPLICATE_CHANNEL (a channel
            named twice).  Anything but ACCEPTED changes
            nothing but the rejection counters (``rejections[(source, reason)]``).
        """
        names = list(names)
        values = list(values)
        if len(names) != len(values):
            return self.reject(source, UNKNOWN_CHANNEL)
        next_due_ns = None
        if NEXT_DUE_ENTRY in names:
            if not self.barrier.is_participant(source):
                return self.reject(source, UNKNOWN_CHANNEL)
            if names.count(NEXT_DUE_ENTRY) > 1:
                return self.reject(source, DUPLICATE_CHANNEL)
            j = names.index(NEXT_DUE_ENTRY)
            if not math.isfinite(values[j]):
                return self.reject(source, NOT_FINITE)
            next_due_ns = int(values[j])
            del names[j], values[j]
        idx = []
        for name, value in zip(names, values, strict=True):
            i = self._index.get(name)
            if i is None:
                return self.reject(source, UNKNOWN_CHANNEL)
            if not math.isfinite(value):
                return self.reject(source, NOT_FINITE)
            idx.append(i)
        if len(set(idx)) != len(idx):
            return self.reject(source, DUPLICATE_CHANNEL)
        if stamp_ns > self.t_ns:
            if self.barrier.is_participant(source):
                self.barrier.answer(source, stamp_ns)
            return self.reject(source, FUTURE)
        if self.mode == "lockstep":
            if stamp_ns < self.t_ns:
                if self.barrier.is_participant(source):
                    self.barrier.answer(source, stamp_ns)  # a timed-out participant rejoins
                return self.reject(source, STALE)
            if self.barrier.is_participant(source):
                self.barrier.answer(source, stamp_ns, next_due_ns)
        else:
            for i in idx:
                if stamp_ns < self.channels[i].stamp_ns:
                    return self.reject(source, STALE)
            if self.barrier.is_participant(source) and stamp_ns == self.barrier.stamp_ns:
                self.barrier.answer(source, stamp_ns)
        for i, value in zip(idx, values, strict=True):
            ch = self.channels[i]
            ch.value = float(value)
            ch.stamp_ns = int(stamp_ns)
            ch.source = source
        if wall_s is not None:
            published = self._publish_wall.get(int(stamp_ns))
            if published is not None:
                self.latency.add(wall_s - published)
        return ACCEPTED

    def reject(self, source: str, reason: str) -> str:
        """Count one refused command of ``source`` for ``reason`` (one of the results of
        :meth:`command`) in :attr:`rejections`; returns ``reason``.  For refusals decided before
        :meth:`command` (a sample that does not decode); the number of sources counted by name is
        bounded (:class:`flight_sim.commands.RejectionCounts`)."""
        return self.rejections.count(source, reason)

    def mark_published(self, wall_s: float) -> None:
        """Record the wall time the current frame's state was published (for latency)."""
        self._publish_wall[self.t_ns] = wall_s
        if len(self._publish_wall) > 256:
            for key in sorted(self._publish_wall)[:-128]:
                del self._publish_wall[key]

    def _update_inputs(self) -> npt.NDArray[np.float64]:
        """Held commands -> applied inputs: failsafe on stale channels, then limits."""
        u = self.u_applied
        for i, ch in enumerate(self.channels):
            if ch.stamp_ns >= 0 and self.t_ns - ch.stamp_ns > self.command_timeout_ns:
                ch.failsafe = True
                u[i] = self._neutral[i]
            else:
                ch.failsafe = False
                u[i] = ch.value
        np.clip(u, self._lo, self._hi, out=u)
        return u

    @property
    def failsafe_channels(self) -> tuple[str, ...]:
        """Names of channels currently held at neutral because their commands stopped."""
        return tuple(
            name for name, ch in zip(self.input_names, self.channels, strict=True) if ch.failsafe
        )

    # ------------------------------------------------------------------ stepping
    def step(self) -> npt.NDArray[np.float64]:
        """One integration step of dt with the held commands (ZOH); returns the new state."""
        u = self._update_inputs()
        self.plant.step(self.t_s, self.x, u, self.dt_s)
        self.step_index += 1
        self.t_ns = self.step_index * self.dt_ns
        if not np.all(np.isfinite(self.x)):
            raise FloatingPointError(f"state became non-finite at t = {self.t_s:.6f} s")
        return self.x

    def advance_frame(self, wall_s: float = 0.0) -> int:
        """Integrate ``publish_every`` steps, update applied inputs at the new time, open the next
        frame's barrier; returns the new frame index."""
        for _ in range(self.publish_every):
            self.step()
        self._update_inputs()
        self.barrier.open(self.frame_index, self.t_ns, wall_s)
        return self.frame_index

    def can_advance(self) -> bool:
        """Lockstep: True once every due, live participant answered the current frame."""
        return self.barrier.complete

    def record_tick(self, compute_s: float, period_s: float, late_ticks: int = 0) -> None:
        """Real-time accounting of one tick: its compute time, whether it overran, ticks
        skipped."""
        t = self.ticks
        t.ticks += 1
        t.compute.add(compute_s)
        if compute_s > period_s:
            t.overruns += 1
        t.missed += int(late_ticks)

    # ------------------------------------------------------------------ outputs
    def specific_force_frd(self) -> npt.NDArray[np.float64]:
        """Specific force (F_non-gravity)/m in FRD [m/s²] at the current state and applied inputs:
        what an IMU accelerometer at the CG measures (the plant's ``specific_force_frd_mps2``)."""
        return self.plant.specific_force_frd_mps2(self.t_s, self.x, self.u_applied)
