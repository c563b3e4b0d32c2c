"""Quadrotor cascaded attitude / position autopilot (seed 001, "Control law", "Choosing gains").

Pure controllers (no ROS).  The design works on the decoupled hover models of
:mod:`flight_sim.quadrotor_linear`; every loop is a state feedback ``Δu = −K Δx``:

* lateral (y, v, φ, p) → L_c:  ``K_lat = [k3 k4, k3, k2, k1]`` (seed: ΔL_c = −k1 Δp − k2 Δφ +
  k3(−k4 Δy − Δv));
* longitudinal (x, u, θ, q) → M_c:  ``K_lon = [−k3 k4, −k3, k2, k1]`` (the sign of the
  position/velocity gains flips because Δu̇ = −g Δθ while Δv̇ = +g Δφ);
* vertical (z, w) → Z_c:  ``K_z = [m ω_z², 2 ζ_z ω_z m]``;
* spin (ψ, r) → N_c:  ``K_ψ = [I_z ω_ψ², 2 ζ_ψ ω_ψ I_z]``.

Pole placement (the seed's method 2): ``k1 = 2ζω_n I``, ``k2 = ω_n² I`` place the attitude poles
(φ, p) exactly at ``−ζω_n ± iω_n√(1−ζ²)``; ``k4 = 1/T`` makes the position loop ``Δẏ = −k4 Δy``
once the inner loops have settled (the seed's T_y = 5 s ⇒ k4 = 0.2); k3 sets the velocity loop
between them: with φ ≈ φ_c the velocity obeys ``Δv̇ = −(g k3/k2)(Δv − v_c)``, so ``k3 = k2 / (g
T_v)`` gives it the time constant T_v.  The seed leaves k3 to tuning; T_v is the gains file's
``velocity_time_constant_s``.  The separation is approximate: :func:`design` reports the exact
eigenvalues of A − BK of the full 4-state loops next to the designed ones.

LQR (the seed's method 4) uses python-control ``lqr`` on the same four models with Bryson weights
``Q = diag(1/x_max²)``, ``R = 1/u_max²`` from the gains file.

The nonlinear law (:class:`QuadrotorController`) applies the same K in the heading frame (position
and velocity errors rotated by ψ), with the tilt, horizontal and vertical speed limits (each loop's
position gain turns into a limited velocity command, identical to K below the limits), a 1/(cos φ
cos θ) thrust correction and a prioritised allocation through the mixer inverse (roll/pitch first,
then collective thrust, then yaw) so attitude control survives rotor saturation.

Modules by job: :mod:`~flight_control.quadrotor.design` (pole placement, LQR, the eigenvalue
report), :mod:`~flight_control.quadrotor.kernels` (compiled control law, allocation, fused closed
loop), :mod:`~flight_control.quadrotor.controller` (setpoints, limits,
:class:`QuadrotorController`) and :mod:`~flight_control.quadrotor.gains_file` (gains files).
"""

from flight_control.quadrotor.controller import (
    LIMITS,
    AttitudeSetpoint,
    ControlLimits,
    QuadrotorController,
    QuadSetpoint,
)
from flight_control.quadrotor.design import (
    LOOP,
    METHODS,
    POLE_PLACEMENT,
    BrysonWeights,
    DesignReport,
    LoopReport,
    LoopSpec,
    LqrSpec,
    PolePlacementSpec,
    QuadGains,
    closed_loop,
    design,
    lqr_gains,
    pole_placement_gains,
    sort_poles,
)
from flight_control.quadrotor.gains_file import (
    TUNING,
    GainsFile,
    controller_from_files,
    load_gains,
)
from flight_control.quadrotor.kernels import (
    MODE_ATTITUDE,
    MODE_POSITION,
    N_CPARAMS,
    allocate,
    allocate_kernel,
    allocate_py,
    attitude_and_ned_velocity,
    attitude_and_ned_velocity_py,
    attitude_and_ned_velocity_scalar,
    closed_loop_run,
    control_law,
    control_law_py,
)

__all__ = [
    "LIMITS",
    "LOOP",
    "METHODS",
    "MODE_ATTITUDE",
    "MODE_POSITION",
    "N_CPARAMS",
    "POLE_PLACEMENT",
    "TUNING",
    "AttitudeSetpoint",
    "BrysonWeights",
    "ControlLimits",
    "DesignReport",
    "GainsFile",
    "LoopReport",
    "LoopSpec",
    "LqrSpec",
    "PolePlacementSpec",
    "QuadGains",
    "QuadSetpoint",
    "QuadrotorController",
    "allocate",
    "allocate_kernel",
    "allocate_py",
    "attitude_and_ned_velocity",
    "attitude_and_ned_velocity_py",
    "attitude_and_ned_velocity_scalar",
    "closed_loop",
    "closed_loop_run",
    "control_law",
    "control_law_py",
    "controller_from_files",
    "design",
    "load_gains",
    "lqr_gains",
    "pole_placement_gains",
    "sort_poles",
]
