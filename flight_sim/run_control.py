"""Halt, stop and real-time catch-up rules of a simulation run (no ROS; the simulator node only
reports).

Rules
-----
* **halt**: a frame whose integration diverges (a non-finite state) is undone, so the last finite
  state stays the published one; a state outside the plant's validity range
  (``plant.check_validity``: the fixed wing's α, β, Mach and atmosphere-table altitude) or below
  the ground plane by more than :data:`GROUND_TOLERANCE_M` stops the run too.  A halted run stays
  halted until :meth:`RunControl.reset` (the node's ``~/reset`` and ``~/retrim``).
* **stop**: with ``stop_at_ns > 0`` the run does not advance past that sim time; reaching it is
  reported once (``finished``); changing ``stop_at_ns`` lets it go on.
* **real-time catch-up**: frames run on absolute deadlines ``t_start + k * frame`` of a monotonic
  clock. A tick runs every frame that came due since the last one, but at most
  :data:`MAX_CATCH_UP_FRAMES`: after a longer stall (the process was descheduled) the deadline base
  moves forward and sim time slips behind the wall clock (counted as missed ticks), as a real-time
  simulator with a real-time factor < 1 does, rather than bursting through seconds of sim time in
  one tick.  Catching up never runs past the stop time.
"""

from dataclasses import dataclass

from flight_sim.plant import Plant
from flight_sim.simtime import NS_PER_S
from flight_sim.simulation import Simulation

#: Real time: frames run in one tick at most after a stall; beyond that sim time slips (missed
#: ticks).
MAX_CATCH_UP_FRAMES = 10
#: Depth below the ground plane (altitude 0 of NED) that counts as ground contact [m] (the plants
#: have no ground model: below it the run is meaningless).
GROUND_TOLERANCE_M = 0.01


@dataclass(frozen=True)
class RealtimeTick:
    """What one real-time tick did (:meth:`RunControl.realtime_tick`).

    Attributes
    ----------
    ran : bool               frames were run: publish the new frame and account the tick
    frames_due : int         frames that were due in this tick (1 on time; more after a stall)
    halt_message : str or None      the run halted in this tick (report it)
    finished_message : str or None  the run has just reached its stop time (report it)
    """

    ran: bool = False
    frames_due: int = 0
    halt_message: str | None = None
    finished_message: str | None = None


class RunControl:
    """The halt / stop / catch-up rules of one run of ``sim`` with ``plant`` (module docstring).

    Parameters
    ----------
    sim : flight_sim.simulation.Simulation
    plant : flight_sim.plant.Plant       (its ``check_validity``)
    stop_at_ns : int                     sim time to stop at [ns]; 0 = never
    max_catch_up_frames : int            frames per real-time tick at most (>= 1)
    ground_tolerance_m : float           depth below z_ned = 0 taken as ground contact [m]
    """

    def __init__(
        self,
        sim: Simulation,
        plant: Plant,
        stop_at_ns: int = 0,
        *,
        max_catch_up_frames: int = MAX_CATCH_UP_FRAMES,
        ground_tolerance_m: float = GROUND_TOLERANCE_M,
    ) -> None:
        if int(max_catch_up_frames) < 1:
            raise ValueError(f"max_catch_up_frames must be >= 1, got {max_catch_up_frames!r}")
        self.sim = sim
        self.plant = plant
        self.max_catch_up_frames = int(max_catch_up_frames)
        self.ground_tolerance_m = float(ground_tolerance_m)
        self._stop_at_ns = int(stop_at_ns)
        self._x_last = sim.x.copy()
        self.reset()

    # ------------------------------------------------------------------ state of the run
    def reset(self) -> None:
        """Running again from the simulation's current state (after ``sim.reset``): no halt, not
        finished, the real-time clock restarts at the next tick."""
        # why the run was stopped (divergence, validity range, ground); None = running
        self.halted: str | None = None
        self.finished = False  # stop_at_ns reached and reported
        # monotonic time of real-time frame 0 [s]; None = not started
        self.rt_start_s: float | None = None
        self.rt_frames = 0  # real-time frames accounted since rt_start_s

    @property
    def stop_at_ns(self) -> int:
        """Sim time at which the run stops advancing [ns]; 0 = never.  Setting it lets a finished
        run go on."""
        return self._stop_at_ns

    @stop_at_ns.setter
    def stop_at_ns(self, value: int) -> None:
        self._stop_at_ns = int(value)
        self.finished = False

    @property
    def frame_period_s(self) -> float:
        """Wall-clock period of one frame in real time [s]."""
        return self.sim.frame_ns / NS_PER_S

    # ------------------------------------------------------------------ halt
    def halt_reason(self) -> str | None:
        """Why the run cannot go on from the current state, or None: the plant's validity range or
        ground contact."""
        x = self.sim.x
        status = self.plant.check_validity(x)
        if not status.ok:
            return "left the model's validity range: " + "; ".join(status.reasons)
        if x[2] > self.ground_tolerance_m:
            return f"ground contact: altitude {-x[2]:.3f} m"
        return None

    def halt(self, reason: str) -> str:
        """Stop the run for ``reason``; returns the message to report (also kept in
        :attr:`halted`)."""
        self.halted = f"{reason} at t = {self.sim.t_s:.6f} s; run stopped"
        return self.halted

    def advance_frame(self, wall_s: float) -> str | None:
        """``sim.advance_frame(wall_s)``, then the halt checks; returns the halt message when this
        frame stopped the run (the state is then the last finite one), else None."""
        self._x_last[:] = self.sim.x
        try:
            self.sim.advance_frame(wall_s)
        except FloatingPointError as exc:
            self.sim.x[:] = self._x_last  # never publish a non-finite state
            return self.halt(f"numerical divergence: {str(exc).split(' at t = ')[0]}")
        reason = self.halt_reason()
        if reason:
            return self.halt(reason)
        return None

    # ------------------------------------------------------------------ stop
    def poll_stop(self) -> tuple[bool, str | None]:
        """``(stopped, finished_message)``: stopped when halted or at the stop time; the message
        only on the call that first sees the stop time reached (report it once)."""
        if self.halted:
            return True, None
        stop = self._stop_at_ns
        if stop > 0 and self.sim.t_ns >= stop:
            if not self.finished:
                self.finished = True
                return True, f"finished at t = {self.sim.t_s:.6f} s"
            return True, None
        return False, None

    # ------------------------------------------------------------------ real time
    def realtime_tick(self, now_s: float) -> RealtimeTick:
        """One real-time tick woken at monotonic time ``now_s`` [s]: runs the frames due (at most
        :attr:`max_catch_up_frames`, never past the stop time, stopping at a halt).  The first tick
        only starts the clock.  Returns a :class:`RealtimeTick`."""
        period = self.frame_period_s
        if self.rt_start_s is None:
            self.rt_start_s = now_s
            return RealtimeTick()
        stopped, finished = self.poll_stop()
        if stopped:
            return RealtimeTick(finished_message=finished)
        # woken at a deadline: count that frame (1e-9 against the rounding of the division)
        due = int((now_s - self.rt_start_s) / period + 1e-9)
        todo = due - self.rt_frames
        if todo <= 0:
            return RealtimeTick()
        run = todo
        if todo > self.max_catch_up_frames:
            self.rt_start_s += (todo - self.max_catch_up_frames) * period
            due = self.rt_frames + self.max_catch_up_frames
            run = self.max_catch_up_frames
        halt = None
        stop = self._stop_at_ns
        for _ in range(run):
            if stop > 0 and self.sim.t_ns >= stop:
                # catching up must not run past stop_at_s (its frame is published by the caller)
                break
            halt = self.advance_frame(now_s)
            if halt:
                break
        self.rt_frames = due
        return RealtimeTick(ran=True, frames_due=todo, halt_message=halt)

    def next_deadline_s(self, now_s: float) -> float:
        """Monotonic time [s] of the next real-time frame: ``now_s`` when the loop (re)starts, one
        period on while the run is stopped (nothing to do, but reset or a new stop time are picked
        up), else the next due frame."""
        period = self.frame_period_s
        if self.rt_start_s is None:
            return now_s
        if self.halted or self.finished:
            return now_s + period
        return self.rt_start_s + (self.rt_frames + 1) * period
