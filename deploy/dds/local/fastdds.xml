<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS profile "local": every process on one host, loopback only.
     Used by the tests and the embedded demo (ECE_DDS_PROFILE=local, the default).
     - UDP on 127.0.0.1 only, unicast discovery to the loopback peers (no 11 s multicast waits);
       maxInitialPeersRange 32 so up to 32 participants per domain find each other.
     - Shared memory with a 16 MiB segment for large Fast DDS <-> Fast DDS samples.
     - 8 MiB socket buffers (the kernel caps them at net.core.[rw]mem_max; raise those for
       10 MB point clouds at rate) and 64 KB datagrams for large messages.
     - Intra-process delivery off: between two participants of one process it skips the
       acknowledgement mechanism, and a reply missed there was never repeated (a test's reply
       reader stalled for good about once in 30 runs under load, tests/bench/RESULTS.md);
       such participants talk over shared memory instead, as separate processes do.
     QoS of every endpoint is set in code (common/bus/qos.hpp); only transport and
     heartbeat settings live here. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <library_settings>
      <intraprocess_delivery>OFF</intraprocess_delivery>
    </library_settings>

    <transport_descriptors>
      <transport_descriptor>
        <transport_id>ece_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>8388608</sendBufferSize>
        <receiveBufferSize>8388608</receiveBufferSize>
        <maxMessageSize>65500</maxMessageSize>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>ece_shm</transport_id>
        <type>SHM</type>
        <segment_size>16777216</segment_size>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="ece_participant" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>ece_shm</transport_id>
          <transport_id>ece_udp</transport_id>
        </userTransports>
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

    <data_writer profile_name="ece_writer" is_default_profile="true">
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="ece_reader" is_default_profile="true">
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
