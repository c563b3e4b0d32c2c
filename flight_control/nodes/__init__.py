"""ROS 2 node adapters of the controllers: translate messages and parameters to core calls."""
