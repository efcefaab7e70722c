<?xml version="1.0" encoding="UTF-8"?>
<!--
  hil rig, one host: shared-memory transport and data sharing for every
  writer and reader; UDPv4 only on 127.0.0.1, as a fallback for same-host
  tools that speak UDP only. Nothing leaves the host (a rig spread over
  hosts uses udp.xml).

  Use: participant: {profiles_file: deploy/profiles/shm.xml, profile: hil_shm}
  Loading this file also makes the data_writer / data_reader profiles below
  the process's defaults (data sharing, preallocated history, 100 ms
  heartbeats); the topic QoS (reliability, history, deadline, liveliness)
  still comes from the rig YAML and overrides them.

  The domain id is the rig config's, never this file's.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>hil_shm_transport</transport_id>
        <type>SHM</type>
        <!-- 1 MiB per participant segment: room for a few hundred samples
             of the largest rig type (Health, ~2.5 kB) in flight. -->
        <segment_size>1048576</segment_size>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>hil_shm_udp_transport</transport_id>
        <type>UDPv4</type>
        <!-- unicast discovery probes participant ids 0..31 on this host
             (Fast DDS default 4: too few for a rig) -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="hil_shm">
      <rtps>
        <name>hil_shm</name>
        <userTransports>
          <transport_id>hil_shm_transport</transport_id>
          <transport_id>hil_shm_udp_transport</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <!-- the default multicast peer (shared memory carries it) plus
               unicast 127.0.0.1 for where loopback has no multicast -->
          <initialPeersList>
            <locator>
              <udpv4>
                <address>239.255.0.1</address>
              </udpv4>
            </locator>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <data_writer profile_name="hil_shm_writer" is_default_profile="true">
      <qos>
        <data_sharing>
          <kind>AUTOMATIC</kind>
        </data_sharing>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="hil_shm_reader" is_default_profile="true">
      <qos>
        <data_sharing>
          <kind>AUTOMATIC</kind>
        </data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
