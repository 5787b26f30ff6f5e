<?xml version="1.0" encoding="UTF-8" ?>
<!-- The bus's pinned Cyclone DDS configuration, compiled into bondline_bus and
     passed to dds_create_domain for every domain unless the user names another
     file. Nothing leaves 127.0.0.1: the loopback interface only, no multicast,
     unicast discovery of the local host, and up to 31 participants per domain
     on this host (the default of 10 runs out when tests run in parallel). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface name="lo"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
