"""flight_sim: the plant.  Pure numpy/scipy core (no ROS import); ROS adapters live in ``flight_sim.nodes``."""
