"""flight_control: controllers, filters, control design and linear analysis.  Pure core (no ROS import);
ROS adapters live in ``flight_control.nodes``."""
