"""Generate the figures of docs/autopilot.md (docs/img/autopilot_*.png) and print the numbers
quoted there.

Run from the repository root:  .venv/bin/python docs/make_autopilot_plots.py
Everything comes from flight_control.design / closed_loop (linear, seed matrices) and
flight_control.offline (nonlinear b747_cruise at 100 Hz).
"""

import math
import warnings
from dataclasses import replace
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from flight_control import closed_loop as cl  # noqa: E402
from flight_control import design, offline  # noqa: E402
from flight_control import loop_metrics as lm  # noqa: E402
from flight_control import statespace as lss  # noqa: E402
from flight_control.autopilot import (
    AutopilotReference,
    RollGains,  # noqa: E402
    YawDamperGains,
    load_gains,
)
from flight_sim.trim import trim  # noqa: E402
from flight_sim.vehicle import load_vehicle  # noqa: E402

warnings.filterwarnings("ignore", category=RuntimeWarning)
IMG = Path(__file__).resolve().parent / "img"


def _finish(fig) -> None:
    """Grid on every axis, layout that keeps titles and labels inside the figure."""
    for a in fig.axes:
        a.grid(True, alpha=0.4)
    fig.tight_layout()


def locus_plot(ax, branches, gains, mark=None, label="") -> None:
    br = np.asarray(branches)
    ax.plot(br.real.ravel(), br.imag.ravel(), ".", ms=2, label=label)
    ax.plot(br[0].real, br[0].imag, "kx", ms=7)
    if mark is not None:
        ax.plot(np.real(mark), np.imag(mark), "r*", ms=10)
    ax.axvline(0.0, color="0.6", lw=0.5)
    ax.axhline(0.0, color="0.6", lw=0.5)
    ax.set_xlabel("Re λ [1/s]")
    ax.set_ylabel("Im λ [rad/s]")
    if label or mark is not None:
        ax.plot([], [], "kx", label="open-loop poles")
        if mark is not None:
            ax.plot([], [], "r*", label="closed loop at the design gain")
        ax.legend(fontsize=8, loc="upper left")


def state_feedback_locus(sys, input_name, row_fn, gains) -> list[np.ndarray]:
    sys = lss.as_statespace(sys)
    b = sys.B[:, [lss.input_index(sys, input_name)]]
    return [np.linalg.eigvals(sys.A - b @ row_fn(k)[None, :]) for k in gains]


def main() -> None:
    IMG.mkdir(exist_ok=True)
    lon, lat, u0 = design.seed001_b747_lon(), design.seed001_b747_lat(), design.U0_B747_MPS
    seed = design.design_b747_seed()
    flown = design.design_b747()

    # 1. pitch hold: root loci of K for P and PI, chosen K = -0.5
    g_th = lss.siso_tf(lon, "elevator", "theta_rad")
    ks = -np.logspace(-3, 1.5, 400)
    s = __import__("control").tf("s")
    fig, axs = plt.subplots(1, 3, figsize=(15, 4.8))
    locus_plot(
        axs[0], lm.root_locus(g_th, ks), ks, seed.analyses["pitch_hold_P"].poles, "P: J = K"
    )
    axs[0].set_title("Pitch hold, P: 1 + K G_θδe = 0 (K < 0)\n★ K = −0.5", fontsize=10)
    locus_plot(
        axs[1],
        lm.root_locus(lss.clean_tf((1 + 1 / s) * g_th), ks),
        ks,
        seed.analyses["pitch_hold_PI"].poles,
        "PI",
    )
    axs[1].set_title("PI: J = K(1 + 1/s)\n★ K = −0.5", fontsize=10)
    locus_plot(
        axs[2],
        lm.root_locus(lss.clean_tf((1 + 1 / s + s) * g_th), ks),
        ks,
        seed.analyses["pitch_hold_PID"].poles,
        "PID",
    )
    axs[2].set_title("PID: J = K(1 + 1/s + s)\n★ K = −0.5", fontsize=10)
    for ax in axs:
        ax.set_xlim(-1.2, 0.1)
        ax.set_ylim(-1.6, 1.6)
    _finish(fig)
    fig.savefig(IMG / "autopilot_pitch_root_locus.png", dpi=110)
    plt.close(fig)

    # 2. pitch steps: linear P/PI/PID (seed form) and nonlinear 2 deg steps
    plant = load_vehicle("b747_cruise")
    tp = trim(plant)
    gains = load_gains("b747_autopilot")
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.2))
    for v in ("P", "PI", "PID"):
        t, y = seed.analyses[f"pitch_hold_{v}"].step_response(100.0)
        axs[0].plot(t, y, label=v)
        info = seed.analyses[f"pitch_hold_{v}"].step_info(200.0)
        print(
            f"linear pitch hold {v}: dc {seed.analyses[f'pitch_hold_{v}'].dc_gain:.3f}, overshoot "
            f"{info['Overshoot']:.1f} %, settling(2 %) {info['SettlingTime']:.1f} s, PM "
            f"{seed.analyses[f'pitch_hold_{v}'].phase_margin_deg:.1f} deg, GM "
            f"{seed.analyses[f'pitch_hold_{v}'].gain_margin:.3g}"
        )
    axs[0].set_title("Seed 747 model, θ/θ_r\n(J on the error, as in the seed)", fontsize=10)
    axs[0].set_xlabel("time [s]")
    axs[0].set_ylabel("θ/θ_r [rad/rad]")
    axs[0].legend()
    for v in ("PI", "PID"):
        g = replace(gains, pitch_hold=replace(gains.pitch_hold, variant=v))

        def ref(t):
            return AutopilotReference(
                theta_rad=tp.theta_rad + (math.radians(2.0) if t >= 1.0 else 0.0)
            )

        res, _ = offline.fly_autopilot(plant, g, tp, ref, 80.0)
        th = np.degrees(res.theta_rad - tp.theta_rad)
        m = offline.step_metrics(res.t_s, th, 0.0, 2.0, 0.05, 1.0)
        print(
            f"nonlinear 2 deg pitch {v}: overshoot {m['overshoot_pct']:.1f} %, settling(0.05 deg) "
            f"{m['settling_time_s']:.1f} s, error at 80 s {m['final_error']:.3f} deg"
        )
        axs[1].plot(res.t_s, th, label=v)
    axs[1].axhline(2.0, color="k", lw=0.5)
    axs[1].set_title("Nonlinear 6-DOF, 2° step at 100 Hz\n(derivative on θ̇)", fontsize=10)
    axs[1].set_xlabel("time [s]")
    axs[1].set_ylabel("Δθ [deg]")
    axs[1].legend()
    _finish(fig)
    fig.savefig(IMG / "autopilot_pitch_steps.png", dpi=110)
    plt.close(fig)

    # 3. SAS: k_q locus with k_theta = -0.5
    kq = -np.linspace(0.0, 3.0, 300)
    jth, jq = lss.state_index(lon, "theta_rad"), lss.state_index(lon, "q_radps")

    def sas_row(k):
        r = np.zeros(4)
        r[jth], r[jq] = -0.5, k
        return r

    fig, ax = plt.subplots(figsize=(6, 4.5))
    locus_plot(
        ax,
        state_feedback_locus(lon, "elevator", sas_row, kq),
        kq,
        seed.analyses["pitch_sas"].poles,
    )
    ax.set_title("θ/q SAS, k_θ = −0.5: locus of k_q ∈ [0, −3]\n★ k_q = −1", fontsize=10)
    _finish(fig)
    fig.savefig(IMG / "autopilot_pitch_sas_locus.png", dpi=110)
    plt.close(fig)
    for m in lm.named_modes(seed.analyses["pitch_sas"].closed_loop):
        print(f"SAS closed loop: {m.name} {m.eigenvalue:.4f} zeta {m.zeta:.3f}")

    # 4. yaw damper: k_r locus with and without washout
    fig, ax = plt.subplots(figsize=(6.5, 4.8))
    krs = -np.linspace(0.0, 5.0, 250)
    for w0, lab in ((0.1, "washout ω0 = 0.1"), (0.0, "no washout")):
        br = [
            cl.yaw_damper(
                lat, YawDamperGains(k_r=k if k else -1e-9, washout_omega0_radps=w0)
            ).poles
            for k in krs
        ]
        mark = cl.yaw_damper(lat, YawDamperGains(k_r=-1.9, washout_omega0_radps=w0)).poles
        locus_plot(
            ax, [np.pad(b, (0, 5 - len(b)), constant_values=np.nan) for b in br], krs, mark, lab
        )
    ax.set_xlim(-1.2, 0.1)
    ax.set_ylim(-1.2, 1.2)
    ax.legend()
    ax.set_title("Yaw damper: locus of k_r ∈ [0, −5]; ★ k_r = −1.9", fontsize=10)
    _finish(fig)
    fig.savefig(IMG / "autopilot_yaw_damper_locus.png", dpi=110)
    plt.close(fig)
    for key in ("yaw_damper", "yaw_damper_no_washout"):
        for m in lm.named_modes(seed.analyses[key].closed_loop):
            print(f"{key}: {m.name} {m.eigenvalue:.4f} zeta {m.zeta:.3f}")

    # 5. roll: linear seed vs flown, nonlinear 30 deg with / without washout
    fig, axs = plt.subplots(2, 2, figsize=(11, 7.5))
    l_p = lat.A[1, 1]
    l_da = lat.B[1, 0]
    pure, gain, tau = cl.roll_inner_pure_roll(l_p, l_da, -1.0)
    print(f"pure roll k_p = -1: gain {gain:.3f}, tau {tau:.3f} s")
    t, y = pure.step_response(10.0)
    axs[0, 0].plot(t, y, label="pure roll (seed)")
    t, y = cl.roll_inner(lat, RollGains(), YawDamperGains()).step_response(10.0)
    axs[0, 0].plot(t, y, label="full lateral + yaw damper")
    axs[0, 0].set_title("Inner loop p/p_r, k_p = −1", fontsize=10)
    axs[0, 0].set_ylabel("p/p_r [(rad/s)/(rad/s)]")
    axs[0, 0].legend()
    for an, lab in (
        (seed.analyses["roll_outer"], "seed k_p −1, k_φ 1.5"),
        (flown.analyses["roll_outer_flown"], "flown"),
    ):
        t, y = an.step_response(40.0)
        axs[0, 1].plot(t, y, label=lab)
        print(
            f"roll outer {lab}: dc {an.dc_gain:.3f}, zeta_min {an.min_damping:.3f}, PM "
            f"{an.phase_margin_deg:.1f}"
        )
    axs[0, 1].set_title("Outer loop φ/φ_r on the full lateral model", fontsize=10)
    axs[0, 1].set_ylabel("φ/φ_r [rad/rad]")
    axs[0, 1].legend()
    for w0, lab in ((0.1, "washout"), (0.0, "no washout")):
        g = replace(gains, yaw_damper=replace(gains.yaw_damper, washout_omega0_radps=w0))

        def ref(t):
            return AutopilotReference(
                theta_rad=tp.theta_rad, phi_rad=math.radians(30.0) if 1.0 <= t < 21.0 else 0.0
            )

        res, _ = offline.fly_autopilot(plant, g, tp, ref, 41.0)
        axs[1, 0].plot(res.t_s, np.degrees(res.phi_rad), label=f"φ, {lab}")
        axs[1, 1].plot(
            res.t_s, np.degrees(res.controls[:, 2] - tp.controls[2]), label=f"δr, {lab}"
        )
        axs[1, 1].plot(res.t_s, np.degrees(res.beta_rad), "--", label=f"β, {lab}")
    axs[1, 0].set_title("Nonlinear 30° bank and roll-out")
    axs[1, 0].set_ylabel("bank angle φ [deg]")
    axs[1, 0].legend()
    axs[1, 1].set_title("Rudder and sideslip")
    axs[1, 1].set_ylabel("Δδr, β [deg]")
    axs[1, 1].legend(fontsize=8)
    for ax in axs.flat:
        ax.set_xlabel("time [s]")
    _finish(fig)
    fig.savefig(IMG / "autopilot_roll.png", dpi=110)
    plt.close(fig)

    rows = design.roll_design_scan(lat, u0)
    print("roll scan (Ts5, OS, k_p, k_phi, ki_phi, k_beta, zeta_min), best 6:")
    for r in rows[:6]:
        print("   ", tuple(round(float(v), 3) for v in r))

    # 6. altitude and heading hold (nonlinear)
    h0 = -tp.state[2]
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.2))
    res, _ = offline.fly_autopilot(
        plant,
        gains,
        tp,
        AutopilotReference(altitude_m=h0 + 300.0, airspeed_mps=tp.airspeed_mps),
        120.0,
        airspeed_hold=True,
    )
    axs[0].plot(res.t_s, res.altitude_m - h0, label="Δh [m]")
    axs[0].plot(res.t_s, 10 * np.degrees(res.theta_rad), label="10·θ [deg]")
    axs[0].plot(res.t_s, 10 * (res.airspeed_mps - tp.airspeed_mps), label="10·ΔV [m/s]")
    axs[0].set_title("Altitude hold + auto-throttle: 300 m climb", fontsize=10)
    axs[0].set_ylabel("Δh [m], 10·θ [deg], 10·ΔV [m/s]")
    axs[0].legend()
    res, _ = offline.fly_autopilot(
        plant,
        gains,
        tp,
        AutopilotReference(
            altitude_m=h0, airspeed_mps=tp.airspeed_mps, psi_rad=math.radians(90.0)
        ),
        120.0,
        airspeed_hold=True,
    )
    axs[1].plot(res.t_s, np.degrees(res.psi_rad), label="ψ [deg]")
    axs[1].plot(res.t_s, np.degrees(res.phi_rad), label="φ [deg]")
    axs[1].plot(res.t_s, res.altitude_m - h0, label="Δh [m]")
    axs[1].set_title("Heading hold: 90° turn", fontsize=10)
    axs[1].set_ylabel("ψ, φ [deg]; Δh [m]")
    axs[1].legend()
    for ax in axs:
        ax.set_xlabel("time [s]")
    _finish(fig)
    fig.savefig(IMG / "autopilot_altitude_heading.png", dpi=110)
    plt.close(fig)
    for key in ("altitude_hold", "heading_hold"):
        an = flown.analyses[key]
        print(
            f"{key}: zeta_min {an.min_damping:.3f}, PM {an.phase_margin_deg:.1f}, max Re "
            f"{np.max(an.poles.real):.4f}"
        )
    print(
        "altitude hold without throttle: max Re pole "
        f"{np.max(flown.analyses['altitude_hold_no_throttle'].poles.real):.4f}"
    )

    # 7. missile
    from flight_control.analysis.linear_model import load_model

    model = load_model("seed000_printed")
    md = design.design_missile(model)
    vgaq = lss.drop_states(model, ["theta_rad", "z_m"])
    jq = lss.state_index(vgaq, "q_radps")
    kqs = -np.linspace(0.0, 1.0, 300)
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.5))

    def q_row(k):
        r = np.zeros(vgaq.nstates)
        r[jq] = k
        return r

    locus_plot(
        axs[0],
        state_feedback_locus(vgaq, "elevator", q_row, kqs),
        kqs,
        md.analyses["q_damper"].poles,
    )
    axs[0].set_title(
        f"Missile q damper: locus of k_q ∈ [0, −1]\n★ k_q = {md.pitch_sas.k_q}", fontsize=10
    )
    axs[0].set_xlim(-8, 0.5)
    for key, lab in (("pitch_hold", "θ/θ_r"), ("altitude_hold", "h/h_r")):
        t, y = md.analyses[key].step_response(30.0)
        axs[1].plot(t, y, label=lab)
        an = md.analyses[key]
        print(
            f"missile {key}: zeta_min {an.min_damping:.3f}, PM {an.phase_margin_deg:.1f}, dc "
            f"{an.dc_gain:.3f}"
        )
    axs[1].set_title("Missile closed loops (seed 000 model)", fontsize=10)
    axs[1].set_xlabel("time [s]")
    axs[1].set_ylabel("θ/θ_r [rad/rad], h/h_r [m/m]")
    axs[1].legend()
    _finish(fig)
    fig.savefig(IMG / "autopilot_missile.png", dpi=110)
    plt.close(fig)
    print("missile gains:", md.pitch_hold, md.pitch_sas, md.altitude_hold)


if __name__ == "__main__":
    main()
