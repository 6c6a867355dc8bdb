<?xml version="1.0" encoding="UTF-8" ?>
<!-- Cyclone DDS for a multi-host cpobu deployment on a closed test LAN:
     one named interface, unicast discovery to the listed peers only (no
     multicast, nothing discovered elsewhere). Replace IFACE and the peer
     addresses; use with  cp-dds-bridge --set dds_config=THIS_FILE
     or CYCLONEDDS_URI=file://THIS_FILE (ROS 2 nodes read the same variable). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces><NetworkInterface name="IFACE" /></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="192.0.2.10" />   <!-- ego host -->
        <Peer address="192.0.2.11" />   <!-- helper / monitor host -->
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
