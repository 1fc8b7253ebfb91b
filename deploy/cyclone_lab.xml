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
    <Discovery>
      <!-- Announce this participant every second instead of every 8 s (10 s lease - 2 s): after a
           link is restored, peers that forgot each other meet again within about a second. -->
      <SPDPInterval>1s</SPDPInterval>
    </Discovery>
  </Domain>
</CycloneDDS>
