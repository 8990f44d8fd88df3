<?xml version="1.0" encoding="UTF-8" ?>
<!-- Cyclone DDS profile "local": every process on one host, loopback only.
     Used by the tests and the embedded demo (ECE_DDS_PROFILE=local, the default).
     - Cyclone disables multicast on lo, so discovery uses the unicast peer 127.0.0.1 with
       automatic participant indices (up to 32 per domain, like the Fast DDS profile).
     - 64 KB datagrams and fragments: large samples cost ~0.7 ms/MiB instead of ~4.8 ms with
       the default 1344 B fragments.
     - Socket buffers of up to 8 MiB (capped by net.core.[rw]mem_max). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
      <FragmentSize>65000B</FragmentSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="default" max="8MB"/>
      <SocketSendBufferSize min="default" max="8MB"/>
    </Internal>
  </Domain>
</CycloneDDS>
