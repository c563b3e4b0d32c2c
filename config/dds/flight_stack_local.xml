<?xml version="1.0" encoding="UTF-8" ?>
<!--
  The default Fast DDS profile of every flight_stack executable (simulator, controllers, analysis,
  replay, flight-analyze's ROS parts; fly has its own copy of this participant in
  fly_participant.xml): a participant that is reachable from this host only.

  * Transports: shared memory, and UDPv4 bound to 127.0.0.1 only (interfaceWhiteList), instead of
    Fast DDS's built-in UDPv4 on every interface (0.0.0.0).
  * Discovery: unicast on 127.0.0.1 (the metatraffic locator below; giving one also stops Fast DDS
    from creating its default multicast discovery locator) with 127.0.0.1 as the initial peer,
    trying 32 participant ports (maxInitialPeersRange), as rmw_fastrtps does for
    ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST.  rmw_fastrtps's own LOCALHOST mode is not used because
    it appends a UDPv4 transport without an interface list, which binds 0.0.0.0 again (measured:
    `ss -ulpn`, see docs/NETWORK.md "Exposure"); flight_ros/dds_profile.py therefore runs this profile
    with ROS_AUTOMATIC_DISCOVERY_RANGE=SYSTEM_DEFAULT, where rmw_fastrtps changes no transport.

  Selected by flight_ros/dds_profile.py before rclpy.init, unless the user set their own
  FASTRTPS_DEFAULT_PROFILES_FILE (or has a DEFAULT_FASTRTPS_PROFILES.xml in the working directory),
  or opted in to other hosts with FLIGHT_STACK_DDS_NETWORK=1 (docs/NETWORK.md).  Fast DDS 2.14.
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
</profiles>
