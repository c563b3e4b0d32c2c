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
process; every node but the simulator gets ``use_sim_time: true``.  Children are spawned before
this process starts ROS (no DDS threads are running at ``fork``), each in its own session, with
``PR_SET_PDEATHSIG = SIGTERM`` so that they end even if the launcher is SIGKILLed.  Their output
goes to ``<log dir>/<name>.log``.

Lockstep (the simulator node's protocol, docs/topics.md)
--------------------------------------------------------
The launcher is itself a lockstep participant named ``fly``: for frame k it waits until both state
topics stamped t_k have arrived (``aero/air_data`` and ``odom``; the Euler angles and body rates
are computed from ``odom``'s quaternion and twist, the same numbers ``aero/euler_ned`` /
``aero/rates_frd`` carry), records the sample and answers on ``actuator_cmd`` with an empty
JointState stamped t_k (``frame_id = fly``).  When a setpoint changes at t_{k+1}, the answer waits:
first until every due controller has answered frame k (the launcher listens to ``actuator_cmd``),
so that no controller computes frame k with the new value; then the new setpoints are published and
the launcher waits until every subscriber has acknowledged them (reliable QoS,
``wait_for_all_acked``); then it answers.  The simulator therefore cannot publish the state t_{k+1}
before the setpoints for t_{k+1} sit in every controller's queue, and no controller sees them
before its answer to t_k (a controller must create its setpoint subscriptions before its state
subscriptions, so that its executor serves them first): two runs give identical state sequences.
The first setpoints go out after frame 0 is answered (a controller with ``wait_for_setpoint`` would
therefore never answer).

Frame 0 is answered only once every participating controller node is in the graph, every setpoint
topic has a subscriber and (with logging) the recorder subscribes to the state topics, plus
``RECORDER_SETTLE_S`` for the publishers to match it (the simulator re-offers frame 0 meanwhile, so
the bag starts at t = 0). Setpoints are published reliable and transient-local (depth 1), so a late
subscriber still gets the present value.

In real-time mode the launcher only listens and publishes the setpoint of the latest state.

Stopping
--------
At the end of the duration (sim time) — with logging, once the recorder has drained its queues (its
CPU use has dropped to idle) — on SIGINT/SIGTERM to the launcher, when a node dies or when sim
time stalls: first the simulator, then every other child: SIGINT, SIGTERM to those still running
after ``--stop-timeout`` s, SIGKILL after another ``--stop-timeout`` s; every child is reaped.

Exit status: 0 all criteria passed; 1 a criterion failed; 2 bad scenario or arguments; 3 a node
died, did not stop cleanly, or the run stalled / timed out; 130 interrupted (SIGINT/SIGTERM).

Modules
-------
:mod:`~flight_apps.fly.cli` (``main``, the console script), :mod:`~flight_apps.fly.run` (one run,
start to verdict), :mod:`~flight_apps.fly.processes` (children: command lines, start, stop),
:mod:`~flight_apps.fly.participant` (the ROS side: lockstep answers, readiness, supervision),
:mod:`~flight_apps.fly.recorder` (samples), :mod:`~flight_apps.fly.setpoints` (setpoint
publication), :mod:`~flight_apps.fly.status` (exit status).
"""
