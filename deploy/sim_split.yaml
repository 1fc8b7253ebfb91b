# deploy/sim.yaml split into the three processes of ../shared/DESIGN.md "Processes": the webcam
# sits on the robot and streams its frames to the laptop, as in the seed. On one machine
# `airpath run deploy/sim_split.yaml` starts all three as supervised child processes; each
# process's `host:` says which machine it belongs to when they are spread over several
# (`--process NAME` starts one by hand).
#
#   airpath run deploy/sim_split.yaml --record /tmp/run_split
#
# Cross-process traffic: camera/image (robot -> laptop, sensor: best effort, keep last 1),
# control/cmd_vel (laptop -> robot, command), robot/pose (robot -> laptop, pose),
# mocap/rigid_body (mocap -> robot, sensor), sim/ground_truth (robot -> mocap and laptop).
domain_id: 45
cyclone_config: cyclone_lo.xml
processes:
  mocap:
    host: localhost
    threads: 2
    components:
      sim_motive:
        type: airpath_mocap::SimMotive
        params: {natnet_version: "4.1", rate_hz: 120, local_address: 127.0.0.1, data_port: 1711,
                 command_port: 1710, transport: unicast}
      natnet_client:
        type: airpath_mocap::NatnetClient
        params: {server_address: 127.0.0.1, local_address: 127.0.0.1, transport: unicast,
                 command_port: 1710, data_port: 1711}
  robot:
    host: localhost
    threads: 2
    components:
      sim_kobuki:
        type: airpath_kobuki::SimKobuki
        params: {pty_link: /tmp/airpath/sim_split_kobuki}
      camera:
        type: airpath_vision::Camera
        params: {source: synthetic, figure: s_curve, path_duration_s: 4.0, pause_s: 1.0}
      kobuki_driver:
        type: airpath_kobuki::KobukiDriver
        params: {device: /tmp/airpath/sim_split_kobuki}
      pose_fusion:
        type: airpath_mocap::PoseFusion
        params: {rigid_body_id: 1}
      odometry_pose:
        type: airpath_mocap::OdometryPose
  laptop:
    host: localhost
    threads: 2
    components:
      blob_detector:
        type: airpath_vision::BlobDetector
        params: {hsv_lo: [45, 100, 70], hsv_hi: [75, 255, 255], min_area_px: 50}
      gesture_segmenter:
        type: airpath_vision::GestureSegmenter
        params: {start_frames: 3, end_timeout_s: 0.5, min_points: 10}
      planner:
        type: airpath_planning::Planner
        params: {fit_size_m: 1.5, anchor: robot}
      path_follower:
        type: airpath_control::PathFollower
      evaluator:
        type: airpath_eval::Evaluator
        params: {actual_source: ground_truth, exit_when_done: true, timeout_s: 120}
