"""Message <-> core conversions for the simulator and controller nodes.
Size: every message <-> core conversion and parameter descriptor of the nodes (one module
converts); the spin loop and shutdown order are already in spin.py / node_shutdown.py.

Frames (REP-103, and :mod:`flight_sim.frames`): the core works in NED (world) / FRD (body); ROS
messages use ENU ``odom`` (world) / FLU ``base_link`` (body).  ``v_enu = P v_ned`` with P =
[[0,1,0],[1,0,0],[0,0,-1]], ``v_flu = S v_frd`` with S = diag(1,-1,-1).  Both P and S are proper
rotations (180° about (1,1,0)/√2 and about x), so the ROS attitude quaternion is
``q_enu_flu = q_P ⊗ q_ned_frd ⊗ q_S`` with q_P = [0, 1/√2, 1/√2, 0], q_S = [0, 1, 0, 0] (scalar
first; ROS messages store x, y, z, w).

The frame conversions themselves are :func:`flight_sim.frames.enu_from_ned` and friends (one module
converts, house style 5).  Every function writes into a message object passed in (messages are
reused, not re-allocated per step).
"""

import gc
import math
import os
import sys

import numpy as np
import rclpy
import rclpy.executors
from rclpy.executors import ExternalShutdownException

from flight_ros import parameters
from flight_ros.node_shutdown import construct_node, init_ros, stop_signal_handling
from flight_ros.spin import spin_fast
from flight_sim import frames, rigid_body
from flight_sim.simtime import NS_PER_S
from flight_sim.simulator_declarations import REALTIME_PRIORITY

ODOM_FRAME = "odom"
BASE_FRAME = "base_link"
NED_FRAME = "ned"
FRD_FRAME = "base_link_frd"

#: Names of the ``aero/air_data`` JointState entries (values in ``position``), in order.
AIR_DATA_NAMES = (
    "airspeed_mps",
    "alpha_rad",
    "beta_rad",
    "mach",
    "qbar_pa",
    "altitude_m",
    "gamma_rad",
    "chi_rad",
)


#: Names of the ``aero/state`` JointState entries before the applied actuators (values in
#: ``position``): the 13-entry rigid-body state in NED/FRD (flight_sim.rigid_body layout,
#: quaternion [w, x, y, z] of FRD w.r.t. NED), the air data, and the 3-2-1 Euler angles.  Then one
#: ``applied_<channel>`` per plant input.
AERO_STATE_NAMES = (
    rigid_body.STATE_NAMES + AIR_DATA_NAMES + rigid_body.EULER_STATE_NAMES[rigid_body.EULER]
)
APPLIED_PREFIX = "applied_"


def aero_state_names(input_names):
    """Full name list of the ``aero/state`` message for a plant with ``input_names``."""
    return list(AERO_STATE_NAMES) + [APPLIED_PREFIX + n for n in input_names]


def aero_state_values(x, outputs, u_applied):
    """Values of ``aero/state`` (order :func:`aero_state_names`)."""
    vals = [float(v) for v in x[:13]]
    vals += [float(v) for v in air_data_values(outputs)]
    vals += [float(outputs.phi_rad), float(outputs.theta_rad), float(outputs.psi_rad)]
    vals += [float(v) for v in u_applied]
    return vals


def stamp_to_ns(stamp):
    """builtin_interfaces/Time -> integer ns."""
    return stamp.sec * NS_PER_S + stamp.nanosec


def set_stamp(stamp, t_ns):
    """Write integer ns into a builtin_interfaces/Time in place."""
    stamp.sec = int(t_ns // NS_PER_S)
    stamp.nanosec = int(t_ns % NS_PER_S)


def state_to_odometry(x, t_ns, msg):
    """Fill nav_msgs/Odometry from a rigid-body state (NED/FRD) in REP-103 form.

    pose: position of the CG in ENU ``odom`` [m] and attitude of FLU ``base_link`` w.r.t. ENU;
    twist: velocity w.r.t. Earth [m/s] and body rates [rad/s], both in FLU ``base_link`` (the child
    frame, as REP-105 / nav_msgs prescribe).
    """
    set_stamp(msg.header.stamp, t_ns)
    pos_enu = frames.enu_from_ned(x[rigid_body.POS_NED])
    p = msg.pose.pose.position
    p.x, p.y, p.z = float(pos_enu[0]), float(pos_enu[1]), float(pos_enu[2])
    quat_enu_flu = frames.quat_enu_flu_from_ned_frd(x[rigid_body.QUAT])
    o = msg.pose.pose.orientation
    o.w, o.x, o.y, o.z = (float(c) for c in quat_enu_flu)
    v = frames.flu_from_frd(x[rigid_body.VEL_FRD])
    w = frames.flu_from_frd(x[rigid_body.OMEGA_FRD])
    tw = msg.twist.twist
    tw.linear.x, tw.linear.y, tw.linear.z = float(v[0]), float(v[1]), float(v[2])
    tw.angular.x, tw.angular.y, tw.angular.z = float(w[0]), float(w[1]), float(w[2])
    return msg


def odometry_to_state(msg, out=None):
    """nav_msgs/Odometry (REP-103) -> 13-entry rigid-body state (NED/FRD); inverse of
    :func:`state_to_odometry`."""
    if out is None:
        out = np.empty(rigid_body.N_STATES)
    p = msg.pose.pose.position
    out[rigid_body.POS_NED] = frames.ned_from_enu((p.x, p.y, p.z))
    o = msg.pose.pose.orientation
    out[rigid_body.QUAT] = frames.quat_ned_frd_from_enu_flu((o.w, o.x, o.y, o.z))
    tw = msg.twist.twist
    out[rigid_body.VEL_FRD] = frames.frd_from_flu((tw.linear.x, tw.linear.y, tw.linear.z))
    out[rigid_body.OMEGA_FRD] = frames.frd_from_flu((tw.angular.x, tw.angular.y, tw.angular.z))
    return out


def imu_fill(msg, t_ns, x, specific_force_frd):
    """Fill sensor_msgs/Imu: orientation (as odom), angular velocity [rad/s] and specific force
    [m/s²] in FLU.

    Covariances are left at zero ("known"): the simulator's IMU is ideal.
    """
    set_stamp(msg.header.stamp, t_ns)
    quat_enu_flu = frames.quat_enu_flu_from_ned_frd(x[rigid_body.QUAT])
    o = msg.orientation
    o.w, o.x, o.y, o.z = (float(c) for c in quat_enu_flu)
    w = frames.flu_from_frd(x[rigid_body.OMEGA_FRD])
    msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z = (
        float(w[0]),
        float(w[1]),
        float(w[2]),
    )
    f = frames.flu_from_frd(specific_force_frd)
    a = msg.linear_acceleration
    a.x, a.y, a.z = float(f[0]), float(f[1]), float(f[2])
    return msg


def vector3_fill(msg, t_ns, xyz):
    """Fill a geometry_msgs/Vector3Stamped (frame_id set by the caller once)."""
    set_stamp(msg.header.stamp, t_ns)
    msg.vector.x, msg.vector.y, msg.vector.z = float(xyz[0]), float(xyz[1]), float(xyz[2])
    return msg


def joint_state_fill(msg, t_ns, values, field="position"):
    """Write values into a JointState whose ``name`` list is already set; ``field`` 'position' or
    'velocity'."""
    set_stamp(msg.header.stamp, t_ns)
    setattr(msg, field, [float(v) for v in values])
    return msg


def joint_state_items(msg):
    """(names, values) of a command JointState: ``position`` entries, one per name.

    Raises
    ------
    ValueError
        if ``position`` does not have one entry per name.
    """
    names = list(msg.name)
    values = list(msg.position)
    if len(values) != len(names):
        raise ValueError(f"JointState has {len(names)} names but {len(values)} positions")
    return names, values


def air_data_values(outputs):
    """The ``aero/air_data`` values (order :data:`AIR_DATA_NAMES`) of a
    :class:`flight_sim.outputs.FlightOutputs`."""
    return (
        outputs.airspeed_mps,
        outputs.alpha_rad,
        outputs.beta_rad,
        outputs.mach,
        outputs.qbar_pa,
        outputs.altitude_m,
        outputs.gamma_rad,
        outputs.chi_rad,
    )


def is_finite_all(values):
    return all(math.isfinite(v) for v in values)


# ------------------------------------------------------------------------------------------------
# Node plumbing shared by the simulator and the controller nodes (kept here so every node adapter
# uses one implementation of the main()/shutdown pattern; the parameter descriptors are
# flight_ros.parameters).


def make_executor():
    """The executor every node spins in: rclpy's SingleThreadedExecutor.

    ``rclpy.experimental.EventsExecutor`` (rclpy 7.1.6) was tried: in this version it neither
    returns from ``spin()`` on SIGINT/SIGTERM nor idles (a process with one 0.5 s timer used a full
    core), so it would break the clean-shutdown contract.  ``FLIGHT_STACK_EXECUTOR=events`` opts in
    for experiments.
    """
    if os.environ.get("FLIGHT_STACK_EXECUTOR", "single") == "events":
        from rclpy.experimental import EventsExecutor  # opt-in only: not loaded by a normal node

        return EventsExecutor()
    return rclpy.executors.SingleThreadedExecutor()


def declare_realtime_priority(node):
    """Declare the read-only ``realtime_priority`` parameter from its declaration
    (:data:`flight_sim.simulator_declarations.REALTIME_PRIORITY`; see
    :func:`apply_realtime_priority`); returns the checked value."""
    s = REALTIME_PRIORITY
    return s.check(
        node.declare_parameter(s.param, s.default, parameters.descriptor_from_setting(s)).value
    )


def realtime_priority_allowed(priority=10):
    """True when this process may use SCHED_FIFO at ``priority`` (tried on the calling thread, then
    undone)."""
    try:
        old = os.sched_getscheduler(0), os.sched_getparam(0)
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(int(priority)))
        os.sched_setscheduler(0, old[0], old[1])
        return True
    except (PermissionError, OSError, AttributeError):
        return False


def apply_realtime_priority(priority, logger):
    """Put every thread of this process (the Python thread and the DDS threads rclpy started) under
    SCHED_FIFO ``priority`` (Linux; 0 = leave the scheduling alone).

    On a loaded machine a real-time frame loop at normal priority waits for the CPU behind every
    other process; with SCHED_FIFO the frame's threads run as soon as they are woken.  Refused by
    the OS without root/CAP_SYS_NICE (or above ``ulimit -r``): then a warning says so and the node
    runs normally. Returns True when the policy was applied to every thread.
    """
    if not priority:
        return False
    try:
        tids = [int(t) for t in os.listdir("/proc/self/task")]
    except OSError:
        tids = [0]
    try:
        for tid in tids:
            os.sched_setscheduler(tid, os.SCHED_FIFO, os.sched_param(int(priority)))
    except (PermissionError, OSError, AttributeError) as exc:
        logger.warning(
            f"realtime_priority {priority}: the OS refused SCHED_FIFO ({exc}); running with "
            "normal "
            "scheduling (needs root or CAP_SYS_NICE and ulimit -r >= the priority)"
        )
        return False
    logger.info(f"SCHED_FIFO priority {priority} for the {len(tids)} threads of this process")
    return True


def run_node(factory, args=None, name="node"):
    """The ``main(args=None)`` pattern: init, build the node, spin, clean shutdown.

    SIGINT and SIGTERM (rclpy's signal handlers) end the spin; returns exit code 0 then.  A node
    that cannot start (invalid ROS arguments, invalid parameter value, unknown vehicle) prints
    ``<name>: cannot start: <reason>`` and returns 2.
    """
    if not init_ros(args, name):
        return 2
    node = None
    code = 0
    try:
        try:
            node = construct_node(factory) if isinstance(factory, type) else factory()
        except (KeyboardInterrupt, ExternalShutdownException):
            return 0
        except Exception as exc:  # rclpy parameter exceptions derive from Exception
            if (
                not rclpy.ok()
            ):  # SIGINT/SIGTERM arrived while starting: a clean stop, not a failure
                return 0
            text = (
                str(exc)
                if isinstance(exc, (ValueError, KeyError, TypeError, FileNotFoundError))
                else f"{type(exc).__name__}: {exc}"
            )
            print(f"{name}: cannot start: {text}", file=sys.stderr)
            return 2
        try:
            # inside the try: a SIGINT during these steps is a clean stop too
            apply_realtime_priority(getattr(node, "realtime_priority", 0), node.get_logger())
            executor = make_executor()
            executor.add_node(node)
            if os.environ.get("FLIGHT_STACK_GC_FREEZE", "1") != "0":
                # Move everything allocated while starting (rclpy, numpy, scipy, the vehicle) out
                # of the collector's generations: a full collection then walks only what the run
                # allocates and cannot stall a frame for milliseconds.  Real-time 250 Hz,
                # alternating 30 s runs: missed ticks 0.013 % / 0.013 % with it, 0.134 % / 0.267 %
                # without (docs/topics.md, "Executor"). FLIGHT_STACK_GC_FREEZE=0 turns it off.
                gc.collect()
                gc.freeze()
            fast = getattr(node, "fast_subscriptions", None)
            fast = tuple(fast()) if fast is not None else ()
            if fast and os.environ.get("FLIGHT_STACK_FAST_SPIN", "1") != "0":
                take_pacing = getattr(node, "fast_pacer", None)
                spin_fast(
                    node, executor, fast, pacer=take_pacing() if take_pacing is not None else None
                )
            else:
                executor.spin()
        except (KeyboardInterrupt, ExternalShutdownException):
            pass
        except Exception:
            if rclpy.ok():
                raise
            # the signal handler shut the context down while the executor was building its wait set
    finally:
        stop_signal_handling()
        # normal collection again before tearing down (see FLIGHT_STACK_GC_FREEZE above)
        gc.unfreeze()
        if node is not None:
            try:
                node.destroy_node()
            except Exception:
                pass
        rclpy.try_shutdown()
    return code
