<?xml version="1.0" encoding="UTF-8" ?>
<!--
  fly's own participant under the opt-in FLIGHT_STACK_DDS_NETWORK=1 (other hosts reachable): Fast
  DDS's built-in transports and discovery, and only the 20 ms writer heartbeat of
  fly_participant.xml (that file says why).
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <data_writer profile_name="flight_stack_fly_writer" is_default_profile="true">
    <times>
      <heartbeatPeriod><sec>0</sec><nanosec>5000000</nanosec></heartbeatPeriod>
    </times>
  </data_writer>
</profiles>
