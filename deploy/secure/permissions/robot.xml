<?xml version="1.0" encoding="UTF-8"?>
<!-- DDS Security permissions of the 'robot' identity (OMG DDS Security 1.1, section 9.4.1.3).
     The robot: kobuki_driver takes the commands and publishes odometry and state, pose_fusion
     and odometry_pose publish robot/pose, the camera streams its frames. sim/ground_truth is
     sim_kobuki's (simulation only): drop it from a lab deployment's copy.
     tools/make_certs fills in the subject (that of the identity certificate) and the validity,
     and signs the result with the permissions CA into DIR/robot/permissions.p7s. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="robot">
      <subject_name>@SUBJECT@</subject_name>
      <validity><not_before>@NOT_BEFORE@</not_before><not_after>@NOT_AFTER@</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish>
          <topics>
            <topic>robot/odometry</topic>
            <topic>robot/pose_odom</topic>
            <topic>robot/pose</topic>
            <topic>robot/state</topic>
            <topic>camera/image</topic>
            <topic>sim/ground_truth</topic>
            <topic>diagnostics</topic>
          </topics>
        </publish>
        <subscribe>
          <topics>
            <topic>control/cmd_vel</topic>
            <topic>mocap/rigid_body</topic>
            <topic>robot/odometry</topic>
            <topic>robot/pose</topic>
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
