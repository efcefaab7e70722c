<?xml version="1.0" encoding="UTF-8"?>
<!--
  hil rig with a discovery server instead of multicast discovery (networks
  without multicast, many participants). Start the server first:

      fast-discovery-server -i 0 -l <ip> -p <port>

  hil_ds_client   a client of server id 0. The address below (127.0.0.1:11811)
                  is only the default: the rig config gives the real one,
                      participant: {profiles_file: deploy/profiles/discovery_server.xml,
                                    profile: hil_ds_client,
                                    discovery_servers: ["10.0.0.5:11811"]}
                  and hil::transport replaces this list with it (entry i is
                  server id i, as in ROS_DISCOVERY_SERVER).
                  User data still flows peer to peer (shared memory on one
                  host, UDP between hosts); only discovery goes through the server.
  hil_ds_server   the same server as a profile, for a process that hosts it
                  itself instead of fast-discovery-server.

  The GUID prefix is the one fast-discovery-server uses for -i 0.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="hil_ds_client">
      <rtps>
        <name>hil_ds_client</name>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>127.0.0.1</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="hil_ds_server">
      <rtps>
        <name>hil_ds_server</name>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
                <port>11811</port>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
