<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profile of the `fly` launcher's own participant (not of the nodes it starts): its writers
  (setpoints, the lockstep answers) send a heartbeat every 5 ms instead of Fast DDS's default 3 s.
  `fly` waits for every subscriber to acknowledge what it published (wait_for_all_acked), and a reader
  acknowledges on a heartbeat: with the default period each run's last wait took 2-2.7 s (measured on
  a 0.5 s quadrotor scenario: 8.6-9.6 s with the default, 6.6-7.1 s with 20 ms).  With logging the
  answer waits for the acknowledgements every 8 frames (backpressure for the recorder), so the period
  bounds the lockstep rate there: 8 frames per 5 ms at most.  A writer with nothing unacknowledged
  sends no periodic heartbeat.
  Used only when FASTRTPS_DEFAULT_PROFILES_FILE is not set by the user.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <data_writer profile_name="flight_stack_fly_writer" is_default_profile="true">
    <times>
      <heartbeatPeriod><sec>0</sec><nanosec>5000000</nanosec></heartbeatPeriod>
    </times>
  </data_writer>
</profiles>
