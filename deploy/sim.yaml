# The whole pipeline in one process on the simulated world:
#   synthetic camera (renders a gesture) -> blob_detector -> gesture_segmenter -> planner
#   -> path_follower -> kobuki_driver <-pty, real Kobuki protocol-> sim_kobuki
#   sim_kobuki -> sim/ground_truth -> sim_motive -UDP, real NatNet-> natnet_client -> pose_fusion
#   evaluator: plan/trajectory + sim/ground_truth + control/status -> run folder
#
#   airpath calibrate deploy/sim.yaml --out /tmp/robot.yaml       # measure the simulated robot
#   airpath run deploy/sim.yaml --params-file /tmp/robot.yaml     # built-in figure, ends by itself
#   airpath run deploy/sim.yaml --params-file deploy/world_nominal.yaml   # the nominal world
#   airpath run deploy/sim.yaml --record /tmp/run1                # the run folder to write
#   airpath run deploy/sim.yaml --set camera.path_file=trail.csv  # replay a recorded gesture (x,y px)
#   airpath run deploy/sim.yaml --set path_follower.controller=seed_arc
#
# The run ends with exit 0 once the robot has finished the path and the evaluator has written
# report.json and plot.png; exit 1 if the follower stopped on a fault. --duration is an upper
# bound only. Topics, QoS profiles and frames: README "Data flow" and ../shared/DESIGN.md.
domain_id: 44
cyclone_config: cyclone_lo.xml
processes:
  sim:
    host: localhost
    threads: 3
    components:
      # The simulated world first, so it is stopped last: the driver's final zero still reaches it.
      # A robot as a lab meets it, which the driver, fusion and follower are not told (calibrate
      # it: tools/demo does; `--params-file deploy/world_nominal.yaml` gives the nominal world):
      # 0.2 s from command to wheels (a real Kobuki, firmware 1.2.0: yujinrobot/kobuki#389) with
      # jitter, slower wheels, uneven wheel travel and slip, a track 2.5 mm wider than the
      # nominal 230 mm, a gyro reading 0.4 % high, and the rigid body's pivot at its markers'
      # centroid, 2 cm off the axle and turned 1.5 deg (Motive puts it there).
      sim_kobuki:
        type: airpath_kobuki::SimKobuki
        params: {pty_link: /tmp/airpath/sim_kobuki, latency_s: 0.2, latency_jitter_s: 0.01,
                 wheel_lag_s: 0.06, left_wheel_scale: 1.004, right_wheel_scale: 0.995,
                 wheel_base_m: 0.2325, slip_fraction: 0.005, gyro_scale: 1.004}
      sim_motive:
        type: airpath_mocap::SimMotive
        params: {natnet_version: "4.1", rate_hz: 120, local_address: 127.0.0.1, data_port: 1611,
                 command_port: 1610, transport: unicast, body_to_base_x_m: -0.017,
                 body_to_base_y_m: 0.011, body_to_base_yaw_rad: 0.026}
      camera:
        type: airpath_vision::Camera
        params: {source: synthetic, figure: s_curve, path_duration_s: 4.0, pause_s: 1.0}
      # Robot side.
      kobuki_driver:
        type: airpath_kobuki::KobukiDriver
        params: {device: /tmp/airpath/sim_kobuki}
      natnet_client:
        type: airpath_mocap::NatnetClient
        params: {server_address: 127.0.0.1, local_address: 127.0.0.1, transport: unicast,
                 command_port: 1610, data_port: 1611}
      pose_fusion:
        type: airpath_mocap::PoseFusion
        params: {rigid_body_id: 1}
      odometry_pose:
        type: airpath_mocap::OdometryPose
      # Laptop side.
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
