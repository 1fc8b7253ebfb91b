<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS for a lab network with multicast (deploy/lab.yaml). Cyclone picks the interface
     itself (autodetermine); on a machine with several (Wi-Fi and the mocap network, say), name the
     one the robot and the laptop share instead:
       <NetworkInterface name="wlan0"/>
     Networks that block multicast need unicast discovery with Peers: README "Networks". -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true"/>
      </Interfaces>
    </General>
  </Domain>
</CycloneDDS>
