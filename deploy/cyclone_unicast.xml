<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS without multicast, for networks that block it (the seed lost days to a campus
     network that did): discovery is sent by unicast to the listed peers instead.
     - AllowMulticast false: nothing is sent to multicast addresses.
     - Peers: EDIT to the addresses of every machine of the deploy (this one may be listed too).
     - ParticipantIndex auto: each participant takes the first free index, so its unicast ports
       are known in advance and a peer's ports can be probed without multicast; MaxAuto... bounds
       how many participants per machine are probed (airpath run: one per process, plus a few for
       `airpath topic`).
     Use it with `cyclone_config: cyclone_unicast.xml` in a deploy (README "Networks"). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <!-- Announce this participant every second instead of every 8 s (10 s lease - 2 s): after a
           link is restored, peers that forgot each other meet again within about a second. -->
      <SPDPInterval>1s</SPDPInterval>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="192.168.1.20"/>
        <Peer Address="192.168.1.30"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
