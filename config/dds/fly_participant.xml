<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profile of the `fly` launcher's own participant (not of the nodes it starts, which use
  flight_stack_local.xml):

  * the participant of flight_stack_local.xml, unchanged (reachable from this host only; that file
    says how and why; test/unit/test_dds_profile.py checks that the two stay identical);
  * its writers (setpoints, the lockstep answers) send a heartbeat every 5 ms instead of Fast DDS's
    default 3 s.  `fly` waits for every subscriber to acknowledge what it published
    (wait_for_all_acked), and a reader acknowledges on a heartbeat: with the default period each
    run's last wait took 2-2.7 s (measured on a 0.5 s quadrotor scenario: 8.6-9.6 s with the
    default, 6.6-7.1 s with 20 ms).  With logging the answer waits for the acknowledgements every 8
    frames (backpressure for the recorder), so the period bounds the lockstep rate there: 8 frames
    per 5 ms at most.  A writer with nothing unacknowledged sends no periodic heartbeat.

  Selected by flight_ros.dds_profile.apply_dds_defaults(..., FLY_PROFILE) unless the user set their
  own FASTRTPS_DEFAULT_PROFILES_FILE; under FLIGHT_STACK_DDS_NETWORK=1, fly_participant_network.xml
  (the heartbeat alone) instead.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>flight_stack_shm</transport_id>
      <type>SHM</type>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>flight_stack_udp_loopback</transport_id>
      <type>UDPv4</type>
      <maxInitialPeersRange>32</maxInitialPeersRange>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="flight_stack_local" is_default_profile="true">
    <rtps>
      <builtin>
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </initialPeersList>
      </builtin>
      <userTransports>
        <transport_id>flight_stack_shm</transport_id>
        <transport_id>flight_stack_udp_loopback</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
  <data_writer profile_name="flight_stack_fly_writer" is_default_profile="true">
    <times>
      <heartbeatPeriod><sec>0</sec><nanosec>5000000</nanosec></heartbeatPeriod>
    </times>
  </data_writer>
</profiles>
