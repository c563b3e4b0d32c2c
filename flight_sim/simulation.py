"""The simulator's pure core: plant + fixed-step RK4 + actuator limits + command hold and failsafe +
lockstep bookkeeping + step-timing statistics.  No ROS import: everything the simulator node does is
runnable and testable here; the node (:mod:`flight_sim.nodes.simulator_node`) only converts messages.

Time
----
Simulation time is kept as an **integer number of nanoseconds** (``t_ns``), so a frame stamp
``t_k = k * frame_ns`` is exact and two lockstep runs produce bit-identical stamps; ``t_s`` is the
float view handed to the plant.  One *frame* is ``publish_every`` integration steps: the state is
published, and in lockstep the barrier is taken, once per frame.

Commands
--------
A command is a set of ``(channel, value)`` pairs with a stamp (the sim time of the state it answers) and
a source (the answering controller's name).  Channels are the plant's ``INPUT_NAMES`` (fixed wing:
``elevator`` [rad], ``aileron`` [rad], ``rudder`` [rad], ``throttle`` [-, 0..1]; quadrotor:
``rotor_0..3`` in the plant's unit).  Values are held (zero-order hold) until the next command of that
channel.  Applied value = ``clip(held, min, max)``; a channel whose last command is older than
``command_timeout_s`` of **sim time** falls back to its neutral (trim) value and is reported as in
failsafe until a fresh command arrives (recovery).  Channels never commanded stay at neutral and are not
in failsafe.

Stamp rules
-----------
* lockstep: only a command stamped with the **current** frame counts; an older stamp is dropped
  (``stale``); a stamp later than the current frame is a protocol error (``future``), dropped.
* realtime: a command answers some earlier state, so any stamp ``<= t`` is accepted unless it is older
  than the channel's last accepted stamp (out of order → ``stale``); a stamp ``> t`` is ``future``.

Lockstep barrier (:class:`LockstepBarrier`)
------------------------------------------
Each configured participant answers every frame whose stamp is a multiple of its own period (its
decimation; default every frame).  The frame is complete when every due, live participant has answered
with the frame's stamp.  A participant that has not answered within a wall-clock timeout is reported by
name and marked *timed out*: later frames no longer wait for it (the run continues with its held
commands and the failsafe) until it answers again, when it rejoins.
"""
import math
from dataclasses import dataclass, field

import numpy as np

from flight_sim import frames, rigid_body
from flight_sim.constants import G0
from flight_sim.integrate import RK4
from flight_sim.simulator_settings import IC_KINDS, INITIAL, SIMULATOR

NS_PER_S = 1_000_000_000

#: Results of :meth:`Simulation.command`.
ACCEPTED, STALE, FUTURE, UNKNOWN_CHANNEL, NOT_FINITE = "accepted", "stale", "future", "unknown_channel", "not_finite"


def ns_from_s(t_s):
    """Seconds -> integer nanoseconds (rounded)."""
    return int(round(t_s * NS_PER_S))


@dataclass(frozen=True)
class ChannelLimits:
    """Limits and neutral value of one actuator channel.

    Attributes
    ----------
    name : str        channel name (a plant ``INPUT_NAMES`` entry)
    min_value, max_value : float   position limits in the channel's unit (rad, fraction, rad/s, N)
    neutral : float   value used before any command and in failsafe (normally the trim value)
    """

    name: str
    min_value: float = -math.inf
    max_value: float = math.inf
    neutral: float = 0.0

    def __post_init__(self):
        if not self.name:
            raise ValueError("ChannelLimits.name must be a non-empty string")
        if math.isnan(self.min_value) or math.isnan(self.max_value) or self.min_value > self.max_value:
            raise ValueError(f"channel {self.name}: min_value {self.min_value} must be <= max_value {self.max_value}")
        if not math.isfinite(self.neutral):
            raise ValueError(f"channel {self.name}: neutral must be finite, got {self.neutral}")


@dataclass(frozen=True)
class Participant:
    """One lockstep participant: a controller name and its period in frames (1 = every frame)."""

    name: str
    every_frames: int = 1

    def __post_init__(self):
        if not self.name or any(c.isspace() for c in self.name):
            raise ValueError(f"participant name must be a non-empty word, got {self.name!r}")
        if self.every_frames < 1:
            raise ValueError(f"participant {self.name}: every_frames must be >= 1, got {self.every_frames}")


def parse_participants(specs, frame_ns):
    """Parse lockstep participant specs ``"name"`` or ``"name@RATE_HZ"``.

    Parameters
    ----------
    specs : sequence of str
    frame_ns : int
        Frame period [ns]; a participant's period ``1/RATE_HZ`` must be a whole number of frames.

    Returns
    -------
    tuple of Participant

    Raises
    ------
    ValueError
        naming the bad spec and what is allowed.
    """
    out = []
    seen = set()
    for spec in specs:
        if not isinstance(spec, str) or not spec.strip():
            raise ValueError(f"lockstep participant {spec!r}: must be 'name' or 'name@rate_hz'")
        name, _, rate = spec.strip().partition("@")
        every = 1
        if rate:
            try:
                rate_hz = float(rate)
            except ValueError:
                raise ValueError(f"lockstep participant {spec!r}: rate {rate!r} is not a number") from None
            if not (rate_hz > 0.0 and math.isfinite(rate_hz)):
                raise ValueError(f"lockstep participant {spec!r}: rate must be > 0 Hz")
            period_ns = NS_PER_S / rate_hz
            every = int(round(period_ns / frame_ns))
            if every < 1 or abs(every * frame_ns - period_ns) > 1.0:
                raise ValueError(f"lockstep participant {spec!r}: period {period_ns * 1e-9:g} s must be a whole "
                                 f"multiple of the frame period {frame_ns * 1e-9:g} s")
        if name in seen:
            raise ValueError(f"lockstep participant {name!r} listed twice")
        seen.add(name)
        out.append(Participant(name, every))
    return tuple(out)


class LockstepBarrier:
    """Which participants answered the current frame; who is late; who timed out (see module doc)."""

    def __init__(self, participants=()):
        self.participants = tuple(participants)
        self._by_name = {p.name: p for p in self.participants}
        self.frame_index = 0
        self.stamp_ns = 0
        self._waiting = set()
        self.timed_out = set()
        self.timeout_counts = {p.name: 0 for p in self.participants}
        self.protocol_errors = {}
        self.frame_open_wall_s = 0.0

    def is_participant(self, name):
        return name in self._by_name

    def open(self, frame_index, stamp_ns, wall_s=0.0):
        """Start waiting for frame ``frame_index`` with stamp ``stamp_ns``."""
        self.frame_index = int(frame_index)
        self.stamp_ns = int(stamp_ns)
        self.frame_open_wall_s = wall_s
        self._waiting = {p.name for p in self.participants
                         if self.frame_index % p.every_frames == 0 and p.name not in self.timed_out}

    def due(self, name):
        """True if ``name`` is expected to answer the current frame (live or timed out)."""
        p = self._by_name.get(name)
        return p is not None and self.frame_index % p.every_frames == 0

    def answer(self, name, stamp_ns):
        """Record an answer; returns ACCEPTED, STALE or FUTURE (non-participants: always ACCEPTED)."""
        if stamp_ns > self.stamp_ns:
            self.protocol_errors[name] = self.protocol_errors.get(name, 0) + 1
            return FUTURE
        if stamp_ns < self.stamp_ns:
            return STALE
        self._waiting.discard(name)
        self.timed_out.discard(name)  # a timed-out participant rejoins by answering
        return ACCEPTED

    @property
    def complete(self):
        return not self._waiting

    @property
    def waiting(self):
        """Names still awaited for this frame, sorted."""
        return tuple(sorted(self._waiting))

    def expire(self, wall_s, timeout_s):
        """Give up on late participants if ``timeout_s`` of wall time passed; returns their names."""
        if self._waiting and wall_s - self.frame_open_wall_s >= timeout_s:
            late = self.waiting
            for name in late:
                self.timed_out.add(name)
                self.timeout_counts[name] += 1
            self._waiting.clear()
            return late
        return ()


class RollingStats:
    """Count, maximum and percentiles of every sample since the last reset (latency / compute time) [s].

    Exact (``numpy.percentile`` of the stored samples) up to :attr:`EXACT_SAMPLES` samples; beyond that the
    percentiles come from a histogram with logarithmic bins of relative width :attr:`RESOLUTION` (0.5 %)
    between :attr:`LOW_S` and :attr:`HIGH_S`, so a query costs the same after an hour as after a second
    (the simulator answers them in the slack of its real-time loop: a percentile of 45,000 stored samples
    took ~0.6 ms, enough to make the next 4 ms frame late) and memory stays fixed.  Histogram percentiles
    are the geometric centre of the bin holding the rank, i.e. within ±0.25 % of the exact value.
    """

    EXACT_SAMPLES = 1000
    RESOLUTION = 0.005
    LOW_S = 1e-7
    HIGH_S = 1e3

    def __init__(self):
        self._inv_log_step = 1.0 / math.log1p(self.RESOLUTION)
        self._bins = int(math.ceil(math.log(self.HIGH_S / self.LOW_S) * self._inv_log_step)) + 1
        self._counts = np.zeros(self._bins, dtype=np.int64)
        self._exact = []
        self.count = 0
        self.max = 0.0

    def add(self, value):
        value = float(value)
        if len(self._exact) < self.EXACT_SAMPLES:
            self._exact.append(value)
        k = int(math.log(value / self.LOW_S) * self._inv_log_step) if value > self.LOW_S else 0
        self._counts[min(k, self._bins - 1)] += 1
        self.count += 1
        if value > self.max:
            self.max = value

    def percentile(self, pct):
        """The ``pct`` percentile (0..100) [s]; NaN without samples."""
        if self.count == 0:
            return math.nan
        if self.count <= self.EXACT_SAMPLES:
            return float(np.percentile(self._exact, pct))
        rank = max(1, int(math.ceil(pct / 100.0 * self.count)))
        k = int(np.searchsorted(np.cumsum(self._counts), rank))
        return min(self.LOW_S * (1.0 + self.RESOLUTION) ** (k + 0.5), self.max)

    def reset(self):
        self._counts[:] = 0
        self._exact.clear()
        self.count = 0
        self.max = 0.0


@dataclass
class ChannelState:
    """Held command of one channel (mutable bookkeeping)."""

    value: float
    stamp_ns: int = -1           # stamp of the last accepted command; -1: never commanded
    source: str = ""
    failsafe: bool = False


@dataclass
class TickStats:
    """Real-time tick accounting: ticks run, ticks missed (a tick started after its successor was due)."""

    ticks: int = 0
    missed: int = 0
    overruns: int = 0
    compute: RollingStats = field(default_factory=RollingStats)


def _plant_stepper(plant, n):
    """The one-step integrator ``step(t, x, u, dt)`` of ``plant``: its own ``step`` when it has the
    whole-step compiled kernel (``has_compiled_step``: FixedWingPlant with the stability-derivative model;
    QuadrotorPlant, whose ``step`` is compiled when the wind is calm or constant and falls back to the Python
    RK4 itself), else ``integrate.RK4(plant.rhs, n, plant.post_step)``.  Both are the same classic RK4 with
    the post-step quaternion renormalisation; they agree to round-off (tested in test_fixed_wing and
    test_quadrotor), the compiled one without the per-stage Python calls (~10x less work per step).
    """
    step = getattr(plant, "step", None)
    compiled = getattr(plant, "has_compiled_step", None)
    if compiled is None:
        compiled = type(plant).__name__ == "QuadrotorPlant"
    if compiled and callable(step):
        return step
    return RK4(plant.rhs, n, getattr(plant, "post_step", None)).step


class Simulation:
    """Plant + RK4 + command hold/limits/failsafe + lockstep barrier, on integer-ns sim time.

    Parameters
    ----------
    plant : object
        The plant protocol of :mod:`flight_sim.plant` (``INPUT_NAMES``, ``rhs``, ``post_step``); the first
        13 states are the rigid-body state of :mod:`flight_sim.rigid_body`.
    x0 : array (n,)
        Initial state (also the reset state).
    limits : sequence of ChannelLimits, optional
        One per plant input, in ``INPUT_NAMES`` order; default ``[-inf, inf]`` with neutral = ``u0``.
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

    def __init__(self, plant, x0, *, limits=None, u0=None, rate_hz=100.0, publish_every=1, mode="lockstep",
                 command_timeout_s=0.5, participants=()):
        for name, value in (("mode", mode), ("rate_hz", rate_hz), ("publish_every", publish_every),
                            ("command_timeout_s", command_timeout_s)):
            SIMULATOR[name].check(value)   # the declared limits (flight_sim.simulator_settings)
        self.plant = plant
        self.input_names = tuple(plant.INPUT_NAMES)
        m = len(self.input_names)
        x0 = np.array(x0, dtype=float)
        n = len(plant.STATE_NAMES)
        if x0.shape != (n,) or not np.all(np.isfinite(x0)):
            raise ValueError(f"x0 must be {n} finite numbers ({', '.join(plant.STATE_NAMES)}), got shape {x0.shape}")
        if limits is None:
            u0 = np.zeros(m) if u0 is None else np.asarray(u0, dtype=float)
            if u0.shape != (m,):
                raise ValueError(f"u0 must have {m} entries ({', '.join(self.input_names)})")
            limits = [ChannelLimits(name, neutral=float(v)) for name, v in zip(self.input_names, u0)]
        limits = tuple(limits)
        if tuple(lim.name for lim in limits) != self.input_names:
            raise ValueError(f"limits must name the plant inputs in order: {', '.join(self.input_names)}")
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
        self._stepper = _plant_stepper(plant, n)
        self._xdot = np.empty(n)
        self.x0 = x0.copy()
        self.x = x0.copy()
        self.u_applied = self._neutral.copy()
        self.channels = [ChannelState(float(v)) for v in self._neutral]
        self.t_ns = 0
        self.step_index = 0
        self.rejections = {}
        self.latency = RollingStats()
        self.ticks = TickStats()
        self._publish_wall = {}
        self.reset()

    # ------------------------------------------------------------------ time and state
    @property
    def t_s(self):
        """Sim time [s]."""
        return self.t_ns / NS_PER_S

    @property
    def frame_index(self):
        return self.step_index // self.publish_every

    def reset(self, x0=None, neutral=None):
        """Back to t = 0 at ``x0`` (default: the stored initial state); clears commands and statistics.

        ``neutral`` (array (m,)) replaces the neutral/trim inputs (re-trim).  Validates before changing.
        """
        if x0 is not None:
            x0 = np.array(x0, dtype=float)
            if x0.shape != self.x0.shape or not np.all(np.isfinite(x0)):
                raise ValueError(f"x0 must be {self.x0.size} finite numbers")
        if neutral is not None:
            neutral = np.array(neutral, dtype=float)
            if neutral.shape != self._neutral.shape or not np.all(np.isfinite(neutral)):
                raise ValueError(f"neutral must be {self._neutral.size} finite numbers")
        if x0 is not None:
            self.x0 = x0
        if neutral is not None:
            self._neutral = np.clip(neutral, self._lo, self._hi)
        self.x[:] = self.x0
        self.t_ns = 0
        self.step_index = 0
        for ch, v in zip(self.channels, self._neutral):
            ch.value, ch.stamp_ns, ch.source, ch.failsafe = float(v), -1, "", False
        self.u_applied[:] = self._neutral
        self.rejections = {}
        self.latency.reset()
        self.ticks = TickStats()
        self._publish_wall = {}
        self.barrier = LockstepBarrier(self.barrier.participants)
        self.barrier.open(0, 0)

    @property
    def neutral(self):
        """Neutral/trim inputs (m,), after clipping to the limits."""
        return self._neutral.copy()

    # ------------------------------------------------------------------ commands
    def command(self, source, names, values, stamp_ns, wall_s=None):
        """Accept a command message.

        Parameters
        ----------
        source : str
            Name of the answering controller (JointState ``header.frame_id`` on the ROS side).
        names : sequence of str
            Channel names, any subset of the plant inputs (may be empty: a pure lockstep answer).
        values : sequence of float
            One value per name, unit of the channel.
        stamp_ns : int
            Sim time of the state this command answers [ns].
        wall_s : float, optional
            Wall-clock receive time [s]; with :meth:`mark_published` gives state→command latency.

        Returns
        -------
        str
            ACCEPTED, STALE, FUTURE, UNKNOWN_CHANNEL or NOT_FINITE.  Anything but ACCEPTED changes
            nothing but the rejection counters (``rejections[(source, reason)]``).
        """
        names = list(names)
        values = list(values)
        if len(names) != len(values):
            return self._reject(source, UNKNOWN_CHANNEL)
        idx = []
        for name, value in zip(names, values):
            i = self._index.get(name)
            if i is None:
                return self._reject(source, UNKNOWN_CHANNEL)
            if not math.isfinite(value):
                return self._reject(source, NOT_FINITE)
            idx.append(i)
        if stamp_ns > self.t_ns:
            if self.barrier.is_participant(source):
                self.barrier.answer(source, stamp_ns)
            return self._reject(source, FUTURE)
        if self.mode == "lockstep":
            if stamp_ns < self.t_ns:
                return self._reject(source, STALE)
            if self.barrier.is_participant(source):
                self.barrier.answer(source, stamp_ns)
        else:
            for i in idx:
                if stamp_ns < self.channels[i].stamp_ns:
                    return self._reject(source, STALE)
            if self.barrier.is_participant(source) and stamp_ns == self.barrier.stamp_ns:
                self.barrier.answer(source, stamp_ns)
        for i, value in zip(idx, values):
            ch = self.channels[i]
            ch.value = float(value)
            ch.stamp_ns = int(stamp_ns)
            ch.source = source
        if wall_s is not None:
            published = self._publish_wall.get(int(stamp_ns))
            if published is not None:
                self.latency.add(wall_s - published)
        return ACCEPTED

    #: Distinct command sources counted by name; later new names are counted as "<other>" (a hostile sender
    #: inventing a new frame_id per message must not grow memory and the diagnostics without bound).
    MAX_COUNTED_SOURCES = 32

    def _reject(self, source, reason):
        key = (source, reason)
        if key not in self.rejections:
            sources = {s for s, _ in self.rejections}
            if source not in sources and len(sources) >= self.MAX_COUNTED_SOURCES:
                key = ("<other>", reason)
        self.rejections[key] = self.rejections.get(key, 0) + 1
        return reason

    def mark_published(self, wall_s):
        """Record the wall time the current frame's state was published (for latency)."""
        self._publish_wall[self.t_ns] = wall_s
        if len(self._publish_wall) > 256:
            for key in sorted(self._publish_wall)[:-128]:
                del self._publish_wall[key]

    def _update_inputs(self):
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
    def failsafe_channels(self):
        """Names of channels currently held at neutral because their commands stopped."""
        return tuple(name for name, ch in zip(self.input_names, self.channels) if ch.failsafe)

    # ------------------------------------------------------------------ stepping
    def step(self):
        """One integration step of dt with the held commands (ZOH); returns the new state."""
        u = self._update_inputs()
        self._stepper(self.t_s, self.x, u, self.dt_s)
        self.step_index += 1
        self.t_ns = self.step_index * self.dt_ns
        if not np.all(np.isfinite(self.x)):
            raise FloatingPointError(f"state became non-finite at t = {self.t_s:.6f} s")
        return self.x

    def advance_frame(self, wall_s=0.0):
        """Integrate ``publish_every`` steps, update applied inputs at the new time, open the next
        frame's barrier; returns the new frame index."""
        for _ in range(self.publish_every):
            self.step()
        self._update_inputs()
        self.barrier.open(self.frame_index, self.t_ns, wall_s)
        return self.frame_index

    def can_advance(self):
        """Lockstep: True once every due, live participant answered the current frame."""
        return self.barrier.complete

    def record_tick(self, compute_s, period_s, late_ticks=0):
        """Real-time accounting of one tick: its compute time, whether it overran, ticks skipped."""
        t = self.ticks
        t.ticks += 1
        t.compute.add(compute_s)
        if compute_s > period_s:
            t.overruns += 1
        t.missed += int(late_ticks)

    # ------------------------------------------------------------------ outputs
    def specific_force_frd(self):
        """Specific force f = (F_non-gravity)/m in FRD [m/s²] at the current state and inputs.

        From the rigid-body equation v̇ = f + R_E^B [0, 0, g] − ω × v (see :mod:`flight_sim.rigid_body`):
        f = v̇ + ω × v − R_E^B [0, 0, g].  What an IMU accelerometer at the CG measures.
        """
        self.plant.rhs(self.t_s, self.x, self.u_applied, self._xdot)
        v = self.x[rigid_body.VEL_FRD]
        w = self.x[rigid_body.OMEGA_FRD]
        g = plant_gravity(self.plant)
        g_frd = frames.dcm_frd_from_ned(self.x[rigid_body.QUAT])[:, 2] * g
        return self._xdot[rigid_body.VEL_FRD] + np.cross(w, v) - g_frd


@dataclass(frozen=True)
class FlightOutputs:
    """Aerospace outputs of a rigid-body state (published on the ``aero/*`` topics).

    Angles [rad], speeds [m/s], altitude [m] (−z_ned), pressure [Pa].  γ = asin(−ż/|v|) flight-path
    angle, χ = atan2(ė, ṅ) course over ground (both w.r.t. Earth); α = atan2(w_a, u_a),
    β = asin(v_a / V_a) of the air-relative FRD velocity (positive β: wind from the right).
    """

    roll_rad: float
    pitch_rad: float
    yaw_rad: float
    airspeed_mps: float
    alpha_rad: float
    beta_rad: float
    mach: float
    qbar_pa: float
    altitude_m: float
    gamma_rad: float
    chi_rad: float


def flight_outputs(x, wind_ned_mps=(0.0, 0.0, 0.0), atmosphere=None):
    """Compute :class:`FlightOutputs` of a 13+ state.

    Parameters
    ----------
    x : array (>=13,)   rigid-body state (layout of :mod:`flight_sim.rigid_body`)
    wind_ned_mps : array (3,)   wind velocity (air w.r.t. Earth) in NED [m/s]
    atmosphere : callable, optional
        ``atmosphere(altitude_m) -> (rho_kgpm3, sound_speed_mps)``; without it Mach and qbar are NaN.
    """
    # plain floats: this runs once per published frame, and numpy's per-call cost on 3-vectors exceeds the
    # arithmetic (R = R_E^B of frames.dcm_frd_from_ned, written out)
    w, qx, qy, qz = (float(c) for c in x[3:7])
    phi, theta, psi = frames.euler_from_quat((w, qx, qy, qz))
    r00, r01, r02 = w * w + qx * qx - qy * qy - qz * qz, 2.0 * (qx * qy + w * qz), 2.0 * (qx * qz - w * qy)
    r10, r11, r12 = 2.0 * (qx * qy - w * qz), w * w - qx * qx + qy * qy - qz * qz, 2.0 * (qy * qz + w * qx)
    r20, r21, r22 = 2.0 * (qx * qz + w * qy), 2.0 * (qy * qz - w * qx), w * w - qx * qx - qy * qy + qz * qz
    u, v, wb = (float(c) for c in x[7:10])
    vn = r00 * u + r10 * v + r20 * wb          # v_ned = R^T v_frd
    ve = r01 * u + r11 * v + r21 * wb
    vd = r02 * u + r12 * v + r22 * wb
    wn, we, wd = (float(c) for c in wind_ned_mps)
    ua = u - (r00 * wn + r01 * we + r02 * wd)  # v_air_frd = v_frd - R wind_ned
    va_ = v - (r10 * wn + r11 * we + r12 * wd)
    wa = wb - (r20 * wn + r21 * we + r22 * wd)
    va = math.sqrt(ua * ua + va_ * va_ + wa * wa)
    alpha = math.atan2(wa, ua) if va > 0 else 0.0
    beta = math.asin(max(-1.0, min(1.0, va_ / va))) if va > 0 else 0.0
    speed = math.sqrt(vn * vn + ve * ve + vd * vd)
    gamma = math.asin(max(-1.0, min(1.0, -vd / speed))) if speed > 0 else 0.0
    chi = math.atan2(ve, vn) if math.hypot(vn, ve) > 0 else psi
    altitude = -float(x[2])
    mach = qbar = math.nan
    if atmosphere is not None:
        rho, a = atmosphere(altitude)
        mach = va / a
        qbar = 0.5 * rho * va * va
    return FlightOutputs(phi, theta, psi, va, alpha, beta, mach, qbar, altitude, gamma, chi)


# ---------------------------------------------------------------------------------------------------
# Building a simulation from a vehicle file and an initial condition (used by the simulator node).



@dataclass(frozen=True)
class InitialCondition:
    """Initial condition of a run: a trim request or a full state.

    Attributes
    ----------
    kind : "trim" | "state"
    airspeed_mps : float   trim airspeed [m/s]; NaN = use ``mach`` or the vehicle's default
    mach : float           trim Mach [-]; NaN = use ``airspeed_mps`` or the vehicle's default
    altitude_m : float     trim altitude [m] (−z_ned); NaN = vehicle default (quadrotor: 0)
    bank_rad : float       bank of a steady coordinated turn [rad] (0: wings level)
    flight_path_rad : float  flight-path angle γ [rad]
    heading_rad : float    initial heading ψ [rad] from north, positive east
    state : tuple          the full plant state (``kind == "state"``), plant ``STATE_NAMES`` order
    """

    kind: str = "trim"
    airspeed_mps: float = math.nan
    mach: float = math.nan
    altitude_m: float = math.nan
    bank_rad: float = 0.0
    flight_path_rad: float = 0.0
    heading_rad: float = 0.0
    state: tuple = ()

    def __post_init__(self):
        if self.kind not in IC_KINDS:
            raise ValueError(f"initial.kind {self.kind!r} is not one of {', '.join(IC_KINDS)}")
        if self.kind == "state" and not self.state:
            raise ValueError("initial.kind = state needs initial.state (the full plant state)")
        if not math.isnan(self.airspeed_mps) and not math.isnan(self.mach):
            raise ValueError("give initial.airspeed_mps or initial.mach, not both")
        for s in INITIAL:   # the declared limits (flight_sim.simulator_settings); NaN = not given
            if s.kind == "float" and not math.isnan(getattr(self, s.name)):
                s.check(getattr(self, s.name), "initial")

    @classmethod
    def from_values(cls, *, kind="trim", airspeed_mps=0.0, mach=0.0, altitude_m=-1.0, bank_deg=0.0,
                    flight_path_deg=0.0, heading_deg=0.0, state=()):
        """From node-parameter values, where 0 (speeds) and −1 (altitude) mean "vehicle default"."""
        return cls(kind=kind, airspeed_mps=airspeed_mps if airspeed_mps > 0 else math.nan,
                   mach=mach if mach > 0 else math.nan, altitude_m=altitude_m if altitude_m >= 0 else math.nan,
                   bank_rad=math.radians(bank_deg), flight_path_rad=math.radians(flight_path_deg),
                   heading_rad=math.radians(heading_deg), state=tuple(float(v) for v in state))


@dataclass(frozen=True)
class SimulatorSettings:
    """Everything the simulator node configures (validated in ``__post_init__``)."""

    vehicle: str = "b747_cruise"
    rate_hz: float = 100.0
    publish_every: int = 1
    mode: str = "lockstep"
    command_timeout_s: float = 0.5
    lockstep_controllers: tuple = ()
    initial: InitialCondition = field(default_factory=InitialCondition)
    wind_ned_mps: tuple = (0.0, 0.0, 0.0)
    stop_at_s: float = 0.0

    def __post_init__(self):
        if not self.vehicle:
            raise ValueError("vehicle must name a vehicle file")
        SIMULATOR.check(self)   # the declared limits (flight_sim.simulator_settings)


@dataclass
class BuiltSimulation:
    """A simulation with its plant and output helpers (returned by :func:`build_simulation`)."""

    sim: Simulation
    plant: object
    wind_ned_mps: np.ndarray
    atmosphere: object
    extra_state_names: tuple
    stop_at_ns: int

    def outputs(self):
        """:class:`FlightOutputs` of the current state.

        When the plant has ``air_data(x)`` (fixed wing), V_a, α, β, Mach and q̄ are the plant's own (its
        atmosphere, density override and wind); otherwise they come from :func:`flight_outputs` (US76).
        """
        out = flight_outputs(self.sim.x, self.wind_ned_mps, None if self._air_data else self.atmosphere)
        if self._air_data is None:
            return out
        air = self._air_data(self.sim.x)
        return FlightOutputs(out.roll_rad, out.pitch_rad, out.yaw_rad, float(air.airspeed_mps), float(air.alpha_rad),
                             float(air.beta_rad), float(air.mach), float(air.qbar_pa), out.altitude_m,
                             out.gamma_rad, out.chi_rad)

    def __post_init__(self):
        self._air_data = getattr(self.plant, "air_data", None)


def plant_gravity(plant):
    """Gravity [m/s²] the plant uses (``g`` attribute or ``params.g_mps2``; default G0)."""
    g = getattr(plant, "g", None)
    if g is None:
        g = getattr(getattr(plant, "params", None), "g_mps2", G0)
    return float(g)


def _atmosphere_fn():
    """``h -> (rho [kg/m³], a [m/s])`` from the US76 model of :mod:`flight_sim.atmosphere`; NaN outside
    its altitude range (−5 km .. 86 km), so a quadrotor below −5 km or a glitch never stops the node."""
    from flight_sim import atmosphere

    def rho_a(h):
        try:
            _, _, rho, a = atmosphere.us76_scalar(h)
        except ValueError:
            return math.nan, math.nan
        return rho, a
    return rho_a


def initial_state(plant, ic):
    """Initial state and neutral inputs ``(x0 (n,), u0 (m,))`` of ``plant`` for ``ic``.

    * ``kind == "state"``: ``ic.state`` as given; u0 = the plant's trim/hover input when it has one.
    * quadrotor (``hover_input``): hover at ``altitude_m`` (default 0) and heading, rotors at hover speed.
    * fixed wing: :func:`flight_sim.trim.trim_fixed_wing` at the requested speed/altitude/bank/γ.
    """
    n = len(plant.STATE_NAMES)
    if hasattr(plant, "hover_input"):
        u0 = np.asarray(plant.hover_input(), dtype=float)
        if ic.kind == "state":
            return _checked_state(plant, ic.state), u0
        h = 0.0 if math.isnan(ic.altitude_m) else ic.altitude_m
        x0 = plant.initial_state(pos_ned_m=(0.0, 0.0, -h), euler_rad=(0.0, 0.0, ic.heading_rad))
        return np.asarray(x0, dtype=float), u0
    from flight_sim import trim
    if ic.kind == "state":
        x0 = _checked_state(plant, ic.state)
        return x0, trim.trim(plant).controls  # neutral = the vehicle's nominal trim
    nominal = getattr(plant, "nominal", None)
    h = ic.altitude_m if not math.isnan(ic.altitude_m) else getattr(nominal, "altitude_m", math.nan)
    if math.isnan(h):
        raise ValueError("initial.altitude_m is needed: the vehicle file has no nominal condition")
    kw = dict(gamma_rad=ic.flight_path_rad, heading_rad=ic.heading_rad,
              bank_rad=ic.bank_rad if ic.bank_rad != 0.0 else None)
    if not math.isnan(ic.mach):
        spec = trim.spec_from_mach(plant, ic.mach, h, **kw)
    else:
        v = ic.airspeed_mps if not math.isnan(ic.airspeed_mps) else getattr(nominal, "airspeed_mps", math.nan)
        if math.isnan(v):
            raise ValueError("initial.airspeed_mps or initial.mach is needed: the vehicle file has no nominal condition")
        spec = trim.TrimSpec(airspeed_mps=v, altitude_m=h, **kw)
    point = trim.trim(plant, spec)  # raises TrimError with the reason when not trimmable
    x0 = np.array(point.state, dtype=float)
    x0[rigid_body.POS_NED] = (0.0, 0.0, -h)
    return x0, np.asarray(point.controls, dtype=float)


def _checked_state(plant, state):
    x = np.array(state, dtype=float)
    names = plant.STATE_NAMES
    if x.shape != (len(names),) or not np.all(np.isfinite(x)):
        raise ValueError(f"initial.state must be {len(names)} finite numbers ({', '.join(names)}), got {len(state)}")
    q = x[rigid_body.QUAT]
    nq = float(np.linalg.norm(q))
    if not 0.5 < nq < 2.0:
        raise ValueError(f"initial.state quaternion (entries 3..6) has norm {nq:g}; expected a unit quaternion")
    x[rigid_body.QUAT] = q / nq
    return x


def plant_limits(plant, u0):
    """ChannelLimits of every plant input, neutral = u0.

    Fixed wing: the vehicle file's actuator position limits (``plant.actuators.lower/upper``; the rate
    limits are the plant's own business).  Quadrotor: [omega_min, omega_max] of the rotors.
    """
    out = []
    act = getattr(plant, "actuators", None)
    params = getattr(plant, "params", None)
    for i, name in enumerate(plant.INPUT_NAMES):
        lo, hi = -math.inf, math.inf
        if act is not None and hasattr(act, "lower"):
            lo, hi = act.lower[i], act.upper[i]
        elif params is not None and hasattr(params, "omega_max_radps"):
            lo, hi = params.omega_min_radps, params.omega_max_radps
        out.append(ChannelLimits(name, float(lo), float(hi), float(u0[i])))
    return out


def build_simulation(settings, plant=None):
    """Load the vehicle (unless ``plant`` is given), find the initial condition, build the Simulation.

    Raises ConfigError / ValueError naming the bad file, key or parameter; nothing is half-built.
    """
    if plant is None:
        from flight_sim.vehicle import load_vehicle
        plant = load_vehicle(settings.vehicle)
    wind = np.asarray(settings.wind_ned_mps, dtype=float)
    if np.any(wind != 0.0):
        setter = getattr(plant, "set_wind_ned", None) or getattr(plant, "set_wind", None)
        if setter is None:
            raise ValueError(f"vehicle {settings.vehicle!r} does not model wind; set wind_ned_mps to [0, 0, 0]")
        setter(wind)
    x0, u0 = initial_state(plant, settings.initial)
    frame_ns = int(round(NS_PER_S / settings.rate_hz)) * settings.publish_every
    participants = parse_participants(settings.lockstep_controllers, frame_ns)
    sim = Simulation(plant, x0, limits=plant_limits(plant, u0), rate_hz=settings.rate_hz,
                     publish_every=settings.publish_every, mode=settings.mode,
                     command_timeout_s=settings.command_timeout_s, participants=participants)
    extra = tuple(plant.STATE_NAMES[rigid_body.N_STATES:])
    return BuiltSimulation(sim, plant, wind, _atmosphere_fn(), extra, ns_from_s(settings.stop_at_s))
