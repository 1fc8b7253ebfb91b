<?xml version="1.0" encoding="UTF-8"?>
<!-- DDS Security permissions of the 'mocap' identity (OMG DDS Security 1.1, section 9.4.1.3).
     The mocap PC: natnet_client publishes the rigid bodies; sim_motive (simulation only) reads
     the simulated robot's ground truth.
     tools/make_certs fills in the subject (that of the identity certificate) and the validity,
     and signs the result with the permissions CA into DIR/mocap/permissions.p7s. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="mocap">
      <subject_name>@SUBJECT@</subject_name>
      <validity><not_before>@NOT_BEFORE@</not_before><not_after>@NOT_AFTER@</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish>
          <topics>
            <topic>mocap/rigid_body</topic>
            <topic>diagnostics</topic>
          </topics>
        </publish>
        <subscribe>
          <topics>
            <topic>sim/ground_truth</topic>
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
