"""rosbag2-compatible MCAP bags: writer, reader and the linear-model report, with no ROS import.

Layout of a bag directory written by :class:`flight_sim.bag.writer.BagWriter`::

    <bag>/metadata.yaml       rosbag2 metadata, version 9 (rewritten on every flush)
    <bag>/<bag>_0.mcap        MCAP, profile ``ros2``, ``ros2msg`` schemas, ``cdr`` messages
    <bag>/<bag>_1.mcap        ... when split by size or duration

See ``docs/bags.md`` for the crash-safety design (what a killed writer leaves behind).
"""
