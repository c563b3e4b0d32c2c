"""ROS 2 node adapters of the plant side: translate messages and parameters to core calls."""
