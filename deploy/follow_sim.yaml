# Follow mode on the simulated world (the seed's proposed extension): simulated Motive streams the
# robot's rigid body (id 1) and a second, moving "leader" body (id 2) walking a circle at
# 0.15 m/s; the follower keeps 0.5 m behind it. No gesture, no planner.
#
#   airpath run deploy/follow_sim.yaml --duration 60
#   airpath topic echo control/status          # state FOLLOWING, controller follow
#   airpath run deploy/follow_sim.yaml --set path_follower.standoff_m=0.8
#
# To follow a point published on target/point (TargetPoint, map) instead of a rigid body:
#   --set path_follower.follow_source=target
domain_id: 46
cyclone_config: cyclone_lo.xml
processes:
  sim:
    host: localhost
    threads: 3
    components:
      sim_kobuki:
        type: airpath_kobuki::SimKobuki
        params: {pty_link: /tmp/airpath/follow_kobuki}
      sim_motive:
        type: airpath_mocap::SimMotive
        params: {natnet_version: "4.1", rate_hz: 120, local_address: 127.0.0.1, transport: unicast,
                 command_port: 1810, data_port: 1811,
                 leader: true, leader_rigid_body_id: 2, leader_figure: circle,
                 leader_x_m: 0.5, leader_y_m: 1.0, leader_yaw_rad: -1.5707963267948966,
                 leader_radius_m: 1.0, leader_speed_m_s: 0.15, leader_start_s: 3.0}
      kobuki_driver:
        type: airpath_kobuki::KobukiDriver
        params: {device: /tmp/airpath/follow_kobuki}
      natnet_client:
        type: airpath_mocap::NatnetClient
        params: {server_address: 127.0.0.1, local_address: 127.0.0.1, transport: unicast,
                 command_port: 1810, data_port: 1811}
      pose_fusion:
        type: airpath_mocap::PoseFusion
        params: {rigid_body_id: 1}
      odometry_pose:
        type: airpath_mocap::OdometryPose
      path_follower:
        type: airpath_control::PathFollower
        params: {mode: follow, follow_source: mocap, leader_rigid_body_id: 2, standoff_m: 0.5}
