<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS on the loopback interface only: processes of one machine find each other and
     nothing leaves the machine. Used by examples.yaml (cyclone_config: cyclone_lo.xml) and by
     hand with CYCLONEDDS_URI=file://$PWD/deploy/cyclone_lo.xml. Linux's "lo" lacks the MULTICAST
     flag, yet delivers multicast sent through it; multicast="true" tells Cyclone so (otherwise it
     warns and falls back to unicast discovery on 127.0.0.1). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" multicast="true"/>
      </Interfaces>
    </General>
  </Domain>
</CycloneDDS>
