"""``flight-analyze bag identify``: robustness to the time defects of real bags, closed-loop
detection, instrumental variables and the reported uncertainty.

References and tolerances
-------------------------
* Truth: the analytic linearization of the 747 at its nominal trim
  (:func:`flight_control.analysis.linear_report.linearize_request`), restricted to
  u, w, q, θ and the elevator.  The recorded flights of the noise tests are made by that linear
  model itself, discretized exactly (zero-order hold, ``scipy.linalg.expm`` of the augmented
  matrix), so the only differences between estimate and truth are the noise and the
  midpoint scheme's O(Δt²) truncation.
* Open loop, white process noise w_k held over each interval (σ known): least squares is
  consistent and its standard error is the textbook σ_j √[(ΦᵀΦ)⁻¹]_ii, computed here from the
  simulated arrays (independent of the code under test).  Tolerance: every A and B entry within
  4.5 of those standard errors (24 entries: a two-sided 4.5σ bound fails with probability
  < 2e-4 in all); the reported (HAC) standard errors within a factor 1.5 of the textbook ones.
* Closed loop, pitch feedback u = k_θ (θ − θ_r) + k_q q with a random-step setpoint θ_r, and a
  coloured disturbance (first-order Gauss–Markov, τ 2 s, as turbulence is): the equation error
  is correlated with the regressors, so least squares is biased (Söderström & Stoica 1989,
  ch. 7–8); IV with instruments from θ_r is consistent.  Checked: LS misses the truth by more
  than 6 of its own standard errors on some entry, IV's errors stay within 4.5 of its standard
  errors, IV's B error is under half of LS's, and the analytic short-period ω_n is inside IV's
  95 % modal interval and outside LS's.  (The short-period eigenvalue itself scatters by 1–27 %
  over seeds at this noise level: the closed loop holds θ, so the data excite it weakly.)
"""

import io
import json
import math

import numpy as np
import pytest
import scipy.linalg

from flight_control.analysis import bag_tools
from flight_control.analysis.bag_identify import identify
from flight_control.analysis.bag_series import BagAnalysisError, open_bag
from flight_sim.bag.schema import QosProfile
from flight_sim.bag.writer import BagWriter

DT = 0.02
LON = ["u_mps", "w_mps", "q_radps", "theta_rad"]


def _ser():
    from rclpy.serialization import serialize_message

    return serialize_message


@pytest.fixture(scope="module")
def lin747():
    from flight_control.analysis import linear_report

    doc = linear_report.linearize_request("b747_cruise", "nominal")
    a, b, _, _ = linear_report.matrices(doc)
    x0 = np.array([doc["trim"]["state"][n] for n in doc["state_names"]])
    u0 = np.array([doc["trim"]["input"][n] for n in doc["input_names"]])
    return doc, a, b, x0, u0


def _x13(x12):
    from flight_sim import frames

    return np.concatenate([x12[0:3], frames.quat_from_euler(*x12[3:6]), x12[6:9], x12[9:12]])


def _write_bag(path, t_s, xs12, us, setpoint=None):
    """/odom (stamped), /actuators (JointState, the input over [t_k, t_k+1] stamped t_k+1, as the
    simulator) and optionally /setpoint/pitch (Float64, at its changes)."""
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64

    from flight_ros import ros_convert

    ser = _ser()
    w = BagWriter(path)
    w.add_topic("/odom", "nav_msgs/msg/Odometry", [QosProfile()])
    w.add_topic("/actuators", "sensor_msgs/msg/JointState", [QosProfile()])
    if setpoint is not None:
        w.add_topic("/setpoint/pitch", "std_msgs/msg/Float64", [QosProfile()])
    odo, js = Odometry(), JointState()
    js.name = ["elevator", "aileron", "rudder", "throttle"]
    last_sp = None
    for k, t in enumerate(t_s):
        t_ns = round(t * 1e9)
        if setpoint is not None and setpoint[k] != last_sp:
            w.write("/setpoint/pitch", ser(Float64(data=float(setpoint[k]))), t_ns)
            last_sp = setpoint[k]
        w.write("/odom", ser(ros_convert.state_to_odometry(_x13(xs12[k]), t_ns, odo)), t_ns)
        if k > 0:
            ros_convert.set_stamp(js.header.stamp, t_ns)
            js.position = [float(v) for v in us[k - 1]]
            w.write("/actuators", ser(js), t_ns)
    w.close()


def _simulate(lin747, rng, n, closed_loop, colored, sigma):
    """Linear 747 (12 states) from trim; returns t, x (n, 12), u (n, 4) (u[k] over
    [t_k, t_k+1]), setpoint θ_r (n,) or None, disturbance per interval (n, 4)."""
    doc, a, b, x0, u0 = lin747
    names = doc["state_names"]
    rows = [names.index(s) for s in LON]
    e = np.zeros((12, 4))
    e[rows, range(4)] = 1.0
    m = np.zeros((12 + 1 + 4, 12 + 1 + 4))
    m[:12, :12], m[:12, 12], m[:12, 13:] = a, b[:, 0], e
    md = scipy.linalg.expm(m * DT)
    phi_d, gam_u, gam_w = md[:12, :12], md[:12, 12], md[:12, 13:]
    # random steps every 1-3 s: elevator ±0.3° (open loop) or θ_r ±2° (closed loop)
    level = np.zeros(n)
    k = 0
    while k < n:
        hold = int(rng.uniform(1.0, 3.0) / DT)
        level[k : k + hold] = rng.choice([-1.0, 1.0])
        k += hold
    dist = np.zeros((n, 4))
    white = rng.standard_normal((n, 4)) * sigma
    if colored:
        alpha = math.exp(-DT / 2.0)
        for k in range(1, n):
            dist[k] = alpha * dist[k - 1] + math.sqrt(1 - alpha * alpha) * white[k]
    else:
        dist = white
    x = np.zeros((n, 12))
    du = np.zeros(n)
    i_th, i_q = names.index("theta_rad"), names.index("q_radps")
    for k in range(n):
        if closed_loop:
            # nose-up elevator is negative (M_δe < 0): u = +k_θ (θ − θ_r) + k_q q
            du[k] = 2.0 * (x[k, i_th] - math.radians(2.0) * level[k]) + 1.5 * x[k, i_q]
        else:
            du[k] = math.radians(0.3) * level[k]
        if k + 1 < n:
            x[k + 1] = phi_d @ x[k] + gam_u * du[k] + gam_w @ dist[k]
    us = np.tile(u0, (n, 1))
    us[:, 0] += du
    sp = (x0[i_th] + math.radians(2.0) * level) if closed_loop else None
    return np.arange(n) * DT, x + x0, us, sp, dist


def _textbook_se(xs, us, sigma, names):
    """σ √diag((ΦᵀΦ)⁻¹) of the midpoint regression, from the simulated arrays."""
    ix = [names.index(s) for s in LON]
    x_mid = 0.5 * (xs[1:, ix] + xs[:-1, ix])
    phi = np.hstack([x_mid, us[:-1, :1], np.ones((len(x_mid), 1))])
    diag = np.diag(np.linalg.inv(phi.T @ phi))[:5]
    return sigma * np.sqrt(diag)  # per regressor (A columns, B), same σ on every row


@pytest.fixture(scope="module")
def open_loop_noise(lin747, tmp_path_factory):
    rng = np.random.default_rng(20261218)
    sigma = 0.02  # [unit/s²] per state row, white, held over each interval
    t, xs, us, _, _ = _simulate(lin747, rng, 4000, closed_loop=False, colored=False, sigma=sigma)
    path = tmp_path_factory.mktemp("bags") / "open_noise"
    _write_bag(path, t, xs, us)
    return path, xs, us, sigma


def test_open_loop_recovers_the_linearization_within_the_noise(open_loop_noise, lin747):
    path, xs, us, sigma = open_loop_noise
    doc = identify(
        open_bag(path), "b747_cruise", state_topic="/odom", actuators_topic="/actuators"
    )
    assert doc["closed_loop"]["detected"] is False
    assert doc["closed_loop"]["feedback_partial_r2"]["elevator"] < 0.05
    assert doc["method"] == "ls"
    se_tb = _textbook_se(xs, us, sigma, lin747[0]["state_names"])
    a_id, a_an = np.array(doc["A_identified"]), np.array(doc["A_analytic"])
    b_id, b_an = np.array(doc["B_identified"])[:, 0], np.array(doc["B_analytic"])[:, 0]
    assert np.all(np.abs(a_id - a_an) < 4.5 * se_tb[None, :4])
    assert np.all(np.abs(b_id - b_an) < 4.5 * se_tb[4])
    se_rep = np.hstack([np.array(doc["A_standard_error"]), np.array(doc["B_standard_error"])])
    ratio = se_rep / se_tb[None, :]
    assert np.all((ratio > 1 / 1.5) & (ratio < 1.5)), ratio
    # the modal interval contains the analytic short period
    sp = min(doc["modes_identified"], key=lambda m: m["re"])
    wn_an = abs(complex(*min((e["re"], e["im"]) for e in doc["eigenvalues_analytic"])))
    lo, hi = sp["natural_frequency_95"]
    assert lo <= wn_an <= hi


def test_open_loop_coloured_disturbance_iv_with_the_inputs(lin747, tmp_path):
    """A coloured equation error (turbulence-like) biases least squares in open loop too; IV
    with instruments from the recorded inputs (``method="iv"``) stays within its errors."""
    rng = np.random.default_rng(20261218)
    t, xs, us, _, _ = _simulate(lin747, rng, 4000, closed_loop=False, colored=True, sigma=0.05)
    _write_bag(tmp_path / "b", t, xs, us)
    kw = {"state_topic": "/odom", "actuators_topic": "/actuators"}
    ls = identify(open_bag(tmp_path / "b"), "b747_cruise", method="ls", **kw)
    iv = identify(open_bag(tmp_path / "b"), "b747_cruise", method="iv", **kw)
    assert iv["iv"]["instrument_source"] == "inputs (open loop)"
    assert _max_z(ls) > 6.0
    assert _max_z(iv) < 4.5


def _max_z(d):
    return max(abs(v) for row in d["A_z_score"] + d["B_z_score"] for v in row if v is not None)


@pytest.fixture(scope="module")
def closed_loop_bags(lin747, tmp_path_factory):
    rng = np.random.default_rng(7)
    t, xs, us, sp, _ = _simulate(lin747, rng, 6000, closed_loop=True, colored=True, sigma=0.05)
    root = tmp_path_factory.mktemp("bags")
    _write_bag(root / "with_setpoint", t, xs, us, setpoint=sp)
    _write_bag(root / "without_setpoint", t, xs, us)
    return root / "with_setpoint", root / "without_setpoint"


def test_closed_loop_iv_is_consistent_where_least_squares_is_biased(closed_loop_bags):
    path, _ = closed_loop_bags
    kw = {"state_topic": "/odom", "actuators_topic": "/actuators"}
    iv = identify(open_bag(path), "b747_cruise", **kw)
    ls = identify(open_bag(path), "b747_cruise", method="ls", **kw)
    assert (
        iv["closed_loop"]["detected"]
        and iv["closed_loop"]["feedback_partial_r2"]["elevator"] > 0.99
    )
    assert iv["method"] == "iv" and iv["iv"]["instrument_signals"] == ["/setpoint/pitch:data"]
    assert ls["notes"] and "biased" in ls["notes"][0]

    assert _max_z(ls) > 6.0
    assert _max_z(iv) < 4.5
    assert iv["B_rel_error"] < 0.5 * ls["B_rel_error"]
    # the analytic short period lies in IV's 95 % modal interval, not in LS's
    wn_an = abs(complex(*min((e["re"], e["im"]) for e in iv["eigenvalues_analytic"])))
    lo, hi = min(iv["modes_identified"], key=lambda m: m["re"])["natural_frequency_95"]
    assert lo <= wn_an <= hi
    lo, hi = min(ls["modes_identified"], key=lambda m: m["re"])["natural_frequency_95"]
    assert not lo <= wn_an <= hi


def test_closed_loop_without_exogenous_signal_is_refused(closed_loop_bags, capsys):
    _, path = closed_loop_bags
    with pytest.raises(BagAnalysisError, match="closed loop.*no exogenous signal"):
        identify(open_bag(path), "b747_cruise", state_topic="/odom", actuators_topic="/actuators")
    rc = bag_tools.main(["identify", str(path), "--vehicle", "b747_cruise"], out=io.StringIO())
    err = capsys.readouterr().err
    assert rc == 1 and err.count("\n") == 1 and "refused: closed loop" in err


# ------------------------------------------------------------------------ time defects of bags
@pytest.fixture(scope="module")
def doublet_bags(tmp_path_factory):
    """60 s of the nonlinear 747 after a ±0.1° elevator doublet, written clean and with the
    defects found in the shipped bags (issue 17): frame 0 written 13 times, 34 frames logged at
    the log time of the first of them (up to 0.66 s before their stamps), and a block of frames
    written after later ones (file order ≠ log-time order)."""
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import JointState

    from flight_ros import ros_convert
    from flight_sim import trim
    from flight_sim.vehicle import load_vehicle

    ser = _ser()
    plant = load_vehicle("b747_cruise")
    point = trim.trim(plant, airspeed_mps=235.9, altitude_m=12192.0)
    x, u0 = np.array(point.state), np.array(point.controls)
    frames_ = []
    odo, js = Odometry(), JointState()
    js.name = list(plant.INPUT_NAMES)
    for k in range(3000):
        t = k * DT
        u = u0.copy()
        u[0] += math.radians(0.1) * ((2 <= t < 4) - (4 <= t < 6))
        t_ns = round(t * 1e9)
        odom = ser(ros_convert.state_to_odometry(x, t_ns, odo))
        x = plant.step(t, x, u, DT)
        t1 = round((t + DT) * 1e9)
        ros_convert.set_stamp(js.header.stamp, t1)
        js.position = [float(v) for v in u]
        frames_.append((t_ns, odom, t1, ser(js)))
    root = tmp_path_factory.mktemp("bags")
    paths = {}
    for kind in ("clean", "defects", "defects_no_stamps"):
        w = BagWriter(root / kind)
        w.add_topic("/odom", "nav_msgs/msg/Odometry", [QosProfile()])
        w.add_topic("/actuators", "sensor_msgs/msg/JointState", [QosProfile()])
        records = []
        for k, (t_ns, odom, t1, act) in enumerate(frames_):
            if kind == "defects_no_stamps":
                odom = _zero_stamp(odom, "nav_msgs/msg/Odometry")
                act = _zero_stamp(act, "sensor_msgs/msg/JointState")
            log_o, log_a = t_ns, t1
            if kind != "clean" and 1200 <= k < 1234:  # logged late-stamped: one log time
                log_o, log_a = 1200 * round(DT * 1e9), 1200 * round(DT * 1e9) + 1
            records += [("/odom", odom, log_o), ("/actuators", act, log_a)]
            if kind != "clean" and k == 0:
                records += [("/odom", odom, log_o)] * 12 + [("/actuators", act, log_a)] * 12
        if kind != "clean":  # frames 2000..2049 written after 2050..2099
            i0, i1, i2 = (records.index(r) for r in _find(records, [2000, 2050, 2100]))
            records = records[:i0] + records[i1:i2] + records[i0:i1] + records[i2:]
        for topic, data, log in records:
            w.write(topic, data, log)
        w.close()
        paths[kind] = root / kind
    return paths


def _find(records, frames_k):
    out = []
    for k in frames_k:
        t_ns = k * round(DT * 1e9)
        out.append(next(r for r in records if r[0] == "/odom" and r[2] == t_ns))
    return out


def _zero_stamp(data, type_name):
    from nav_msgs.msg import Odometry
    from rclpy.serialization import deserialize_message
    from sensor_msgs.msg import JointState

    cls = {"nav_msgs/msg/Odometry": Odometry, "sensor_msgs/msg/JointState": JointState}
    msg = deserialize_message(data, cls[type_name])
    msg.header.stamp.sec = msg.header.stamp.nanosec = 0
    return _ser()(msg)


def test_repeated_and_out_of_order_times_do_not_crash(doublet_bags):
    kw = {"state_topic": "/odom", "actuators_topic": "/actuators"}
    clean = identify(open_bag(doublet_bags["clean"]), "b747_cruise", **kw)
    bad = identify(open_bag(doublet_bags["defects"]), "b747_cruise", **kw)
    # header stamps give the true times: the same samples, the same model
    assert bad["time_base"] == "header.stamp"
    assert bad["data"]["state_duplicates_dropped"] == 12
    np.testing.assert_allclose(bad["A_identified"], clean["A_identified"], rtol=1e-9, atol=1e-15)
    assert clean["A_rel_error"] < 0.005
    # log times only (stamps zero): the 34 frames at one log time collapse to one sample (the
    # last logged) and the interval around them is a gap, left out; no NaN, no LinAlgError
    rc = bag_tools.main(
        ["identify", str(doublet_bags["defects_no_stamps"]), "--vehicle", "b747_cruise", "--json"],
        out=(buf := io.StringIO()),
    )
    assert rc == 0
    doc = json.loads(buf.getvalue())
    assert doc["time_base"] == "log time"
    assert doc["data"]["state_duplicates_dropped"] == 12 + 33
    assert doc["data"]["gaps_skipped"] >= 1
    assert doc["A_rel_error"] < 0.01


# ------------------------------------------------------------------------------- estimators
def test_hac_equals_the_newey_west_sum():
    """ident_fit.hac (moving sums) against the Newey–West definition
    Σ_k g_k g_kᵀ + Σ_l (1 − l/(L+1)) (Γ_l + Γ_lᵀ) written out."""
    from flight_control.analysis import ident_fit

    rng = np.random.default_rng(3)
    g = rng.standard_normal((400, 3)).cumsum(axis=0) * 0.1 + rng.standard_normal((400, 3))
    for lag_max in (0, 1, 9):
        s = g.T @ g
        for lag in range(1, lag_max + 1):
            gam = g[lag:].T @ g[:-lag]
            s += (1 - lag / (lag_max + 1)) * (gam + gam.T)
        np.testing.assert_allclose(ident_fit.hac(g, lag_max), s, rtol=1e-10, atol=1e-9)


def test_feedback_test_separates_exogenous_inputs_from_feedback():
    """Exogenous: white noise, random steps, a pure sine (an exact recursion of its own past):
    ≈ 0.  Feedback u = −K x (+ an unrecorded setpoint step): ≈ 1."""
    from flight_control.analysis import ident_fit

    rng = np.random.default_rng(5)
    n, dt = 3000, 0.02
    a_d = np.array([[0.99, 0.05], [-0.05, 0.98]])
    b_d = np.array([0.0, 0.02])

    def run(u_of):
        x = np.zeros((n, 2))
        u = np.zeros(n)
        for k in range(n):
            u[k] = u_of(k, x[k])
            if k + 1 < n:
                x[k + 1] = a_d @ x[k] + b_d * u[k] + 1e-3 * rng.standard_normal(2)
        return u[:, None], x

    white = rng.standard_normal(n)
    steps = np.repeat(rng.choice([-1.0, 1.0], n // 100), 100)
    for u_of in (
        lambda k, x: white[k],
        lambda k, x: steps[k],
        lambda k, x: math.sin(0.7 * k * dt),
    ):
        assert ident_fit.feedback_test(*run(u_of))[0] < 0.05
    sp = np.where(np.arange(n) < n // 2, 0.0, 1.0)
    assert ident_fit.feedback_test(*run(lambda k, x: -(2.0 * x[0] + 0.5 * x[1])))[0] > 0.95
    assert ident_fit.feedback_test(*run(lambda k, x: sp[k] - 2.0 * x[0] - 0.5 * x[1]))[0] > 0.95
