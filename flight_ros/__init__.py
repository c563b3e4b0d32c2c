"""flight_ros: the ROS 2 adapter layer shared by every node (simulator, controllers, analysis,
replay).

Message <-> core conversions and parameter descriptors (:mod:`flight_ros.ros_convert`), the
JointState CDR fast path (:mod:`flight_ros.cdr_joint_state`), process start-up and shutdown order
(:mod:`flight_ros.node_shutdown`), the DDS defaults that keep a process to this host
(:mod:`flight_ros.dds_profile`), message classes resolved only against installed interface
packages (:mod:`flight_ros.messages`) and the hot-path spin loop (:mod:`flight_ros.spin`).  Part of
layer 3 (ROS adapters) of the table in docs/ARCHITECTURE.md: it may import the plant and control
cores; the node modules (``flight_sim.nodes``, ``flight_control.nodes``) import it, never the other
way round.
"""
