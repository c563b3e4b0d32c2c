"""flight_sim: the plant core (layer 1, docs/ARCHITECTURE.md).  Pure numpy/scipy (no ROS import, no
flight_control import); its node modules live in ``flight_sim.nodes`` (layer 3), the adapter code
they share in ``flight_ros``."""
