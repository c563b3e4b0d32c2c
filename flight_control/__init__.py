"""flight_control: controllers, filters, control design and linear analysis: the control core
(layer 2, docs/ARCHITECTURE.md), which may import the plant core ``flight_sim`` and no ROS module;
the controller nodes live in ``flight_control.nodes`` (layer 3)."""
