"""``fly SCENARIO.yaml``: start every node of a scenario in its own process, drive its setpoints on
the sim clock, record what its acceptance criteria need, stop everything, print the
tracking-metrics table.

Processes
---------
``simulator``, one process per controller of the scenario (``<venv>/bin/<executable> --ros-args …``
or the scenario's own command for a user's controller) and, with logging, the ``analysis`` node (an
MCAP bag under ``--log-dir``; in lockstep with ``deterministic: true`` and the topics of
:func:`~flight_apps.fly.processes.recorded_topics`, so that two runs give byte-identical bags,
docs/bags.md).  Parameters go through a params file per
process; the recorder and a user's own controller command get ``use_sim_time: true``, this
package's controllers do not (their time base is the stamp of ``aero/state``, and a ``/clock``
subscription each cost the simulator one delivery per frame).  Children are started before
this process starts ROS (no DDS threads are running at ``fork``), each in its own session, with
``PR_SET_PDEATHSIG = SIGTERM`` so that they end even if the launcher is SIGKILLed; this package's
own nodes are forked with their modules imported once (:mod:`~flight_apps.fly.forked`), a user's
command is exec'd.  Their output goes to ``<log dir>/<name>.log``.  The run has a ROS domain of its
own (:mod:`~flight_apps.fly.domain`, ``--domain``).

Lockstep (the simulator node's protocol, docs/topics.md)
--------------------------------------------------------
The launcher is itself a lockstep participant named ``fly``: for frame k it waits for
``aero/state`` stamped t_k (one message with the state, the air data, the Euler angles and the
applied commands; read from its serialized bytes, :mod:`~flight_apps.fly.recorder`) and records
the sample.  It answers on ``actuator_cmd`` (a JointState stamped t_k, ``frame_id = fly``) only the
frames where it must hold the simulator: the frame before each setpoint change and every
``ANSWER_EVERY_FRAMES`` (8) frames; each answer names the next frame it will answer
(:data:`flight_sim.lockstep.NEXT_DUE_ENTRY`), and the simulator does not wait for it before
(:mod:`flight_sim.lockstep`, "Deferring").  Answering every frame put a fifth process and a fifth
answer on the critical path of every frame (docs/scenarios.md, "Wall time of a run").
When a setpoint changes at t_{k+1}, the answer to frame k waits: first until every due controller
has answered frame k (the launcher listens to ``actuator_cmd``), so that no controller computes
frame k with the new value; then the new setpoints are published and the launcher waits until
every subscriber has acknowledged them (reliable QoS, ``wait_for_all_acked``); then it answers.
The simulator therefore cannot publish the state t_{k+1} before the setpoints for t_{k+1} sit in
every controller's queue, and no controller sees them before its answer to t_k (a controller must
create its setpoint subscriptions before its state subscriptions, so that its executor serves
them first): two runs give identical state sequences.
The first setpoints go out after frame 0 is answered (a controller with ``wait_for_setpoint`` would
therefore never answer).

Frame 0 is answered only once every participating controller node is in the graph, every setpoint
topic has a subscriber and (with logging) the recorder subscribes to the state topics, plus
``RECORDER_SETTLE_S`` (0.5 s) for the publishers to match it (the simulator re-offers frame 0
meanwhile, so the bag starts at t = 0). Setpoints are published reliable and transient-local
(depth 1), so a late subscriber still gets the present value.

In real-time mode the launcher only listens and publishes the setpoint of the latest state.

Stopping
--------
At the end of the duration (sim time) — in lockstep with logging, once the recorder reports
(``analysis: received`` on /diagnostics, :mod:`flight_sim.nodes.recorder_progress`) that it holds
every frame of every frame topic, while the simulator still runs to resend what the recorder lost
(at most ``RECORDER_DRAIN_TIMEOUT_S``, 10 s, then a line names what is missing) — on
SIGINT/SIGTERM to the launcher, when a node dies or when sim time stalls: every child but the
recorder at once, then the recorder: SIGINT, SIGTERM to those still running after
``--stop-timeout`` s, SIGKILL after another ``--stop-timeout`` s (the recorder, closing its bag,
gets ``--stop-timeout`` s at a time for as long as it keeps working); every child is reaped.  The
bag is then checked from its metadata (:mod:`~flight_apps.fly.bagcheck`: one message per frame on
every state topic).

While it runs, a progress line (sim time, wall time, real-time factor) goes to stderr; at the end
``fly: wall … s: start-up … s, flight … s (…x real time), stop … s`` and, when the run directory
is kept (``--log-dir``), the report (:mod:`~flight_apps.fly.report`; ``--no-plots`` skips it).

Exit status (:mod:`~flight_apps.fly.status`, table in docs/scenarios.md): 0 all criteria passed; 1
a criterion failed; 2 bad scenario or arguments; 3 a node died, did not stop cleanly, or the run
stalled / timed out; 4 the flight passed but the recording failed; 130 interrupted.

Modules
-------
:mod:`~flight_apps.fly.cli` (``main``, the console script), :mod:`~flight_apps.fly.run` (one run,
start to verdict), :mod:`~flight_apps.fly.processes` (children: command lines, start, stop),
:mod:`~flight_apps.fly.participant` (the ROS side: lockstep answers, readiness, supervision),
:mod:`~flight_apps.fly.recorder` (samples), :mod:`~flight_apps.fly.setpoints` (setpoint
publication), :mod:`~flight_apps.fly.status` (exit status), :mod:`~flight_apps.fly.forked`
(nodes started by fork), :mod:`~flight_apps.fly.domain` (the run's ROS domain),
:mod:`~flight_apps.fly.progress` (progress line, wall-time phases),
:mod:`~flight_apps.fly.bagcheck` (is the bag complete), :mod:`~flight_apps.fly.report` (plots
and report.md).
"""
