<?xml version="1.0" encoding="UTF-8"?>
<!-- DDS Security governance of the airpath domains (OMG DDS Security 1.1, section 9.4.1.2),
     signed by the permissions CA into DIR/governance.p7s by tools/make_certs.
     - Only participants with an identity of the project's identity CA join (authentication
       required, join access control on); discovery and liveliness traffic is encrypted.
     - Every topic is read- and write-access controlled (each process's permissions say what it
       may publish and subscribe) and encrypted and authenticated (AES-GCM): the commands
       (control/*) and poses (robot/*, mocap/*) above all, but every other topic steers the robot
       too - camera frames become the gesture, the gesture the path, the path the commands. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>230</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
