<?xml version="1.0" encoding="UTF-8"?>
<!-- DDS Security permissions of the 'laptop' identity (OMG DDS Security 1.1, section 9.4.1.3).
     The laptop: vision, planning, the path follower (the only identity that may publish
     control/cmd_vel) and the evaluator.
     tools/make_certs fills in the subject (that of the identity certificate) and the validity,
     and signs the result with the permissions CA into DIR/laptop/permissions.p7s. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="laptop">
      <subject_name>@SUBJECT@</subject_name>
      <validity><not_before>@NOT_BEFORE@</not_before><not_after>@NOT_AFTER@</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish>
          <topics>
            <topic>vision/blob</topic>
            <topic>gesture/stroke</topic>
            <topic>plan/path</topic>
            <topic>plan/trajectory</topic>
            <topic>control/cmd_vel</topic>
            <topic>control/status</topic>
            <topic>diagnostics</topic>
          </topics>
        </publish>
        <subscribe>
          <topics>
            <topic>camera/image</topic>
            <topic>vision/blob</topic>
            <topic>gesture/stroke</topic>
            <topic>gesture/command</topic>
            <topic>plan/trajectory</topic>
            <topic>robot/pose</topic>
            <topic>robot/state</topic>
            <topic>mocap/rigid_body</topic>
            <topic>target/point</topic>
            <topic>control/status</topic>
            <topic>sim/ground_truth</topic>
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
