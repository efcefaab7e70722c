<?xml version="1.0" encoding="UTF-8"?>
<!--
  hil rig over UDPv4 only (no shared memory, no data sharing): for a rig
  spread over several hosts, or to measure the network path on one host.

  hil_udp            every interface; discovery by multicast (239.255.0.1)
                     and unicast to 127.0.0.1, so it also works where the
                     loopback interface carries no multicast.
  hil_udp_loopback   127.0.0.1 only: nothing leaves the host (tests, CI).

  Use: participant: {profiles_file: deploy/profiles/udp.xml, profile: hil_udp}
  Ports follow the domain id of the rig config (7400 + 250 * id + ...).

  Data sharing (Fast DDS's same-host path through /dev/shm) does not care
  about transports, so loading this file also makes data sharing OFF the
  default of every writer and reader of the process (a topic QoS with
  data_sharing: auto would turn it back on).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>hil_udp_transport</transport_id>
        <type>UDPv4</type>
        <!-- unicast discovery probes participant ids 0..31 of each peer
             (Fast DDS default 4: too few for a rig on one host) -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>hil_udp_loopback_transport</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="hil_udp">
      <rtps>
        <name>hil_udp</name>
        <userTransports>
          <transport_id>hil_udp_transport</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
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

    <participant profile_name="hil_udp_loopback">
      <rtps>
        <name>hil_udp_loopback</name>
        <userTransports>
          <transport_id>hil_udp_loopback_transport</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <data_writer profile_name="hil_udp_writer" is_default_profile="true">
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
    </data_writer>

    <data_reader profile_name="hil_udp_reader" is_default_profile="true">
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
