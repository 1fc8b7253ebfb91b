# Real hardware: a webcam on the robot, a Kobuki on /dev/kobuki, OptiTrack Motive streaming
# NatNet on the lab network. Processes as in ../shared/DESIGN.md; `host:` is the machine's name
# (`hostname`, or its first label): on each machine `airpath run deploy/lab.yaml` starts the
# processes placed there. Edit the values marked EDIT for your lab. Every parameter of every type
# is listed, with units and defaults, by `airpath components TYPE`.
#
# Calibrate first, once per robot and rigid body (src/airpath_calibration/README.md): on the
# computer with the Kobuki's serial port, with 1 m x 1 m free around the robot,
#   airpath calibrate deploy/lab.yaml --out robot.yaml
# measures the dead time, wheel lag, wheel scales and base, gyro scale, the rigid body's offset
# from base_link and the mocap latency (~1 min), and every run then takes them:
#   airpath run deploy/lab.yaml --params-file robot.yaml
#
#   robot computer:  airpath run deploy/lab.yaml             (starts 'robot')
#   laptop:          airpath run deploy/lab.yaml --record runs/first   (starts 'laptop', 'mocap')
#
# Safety: the Kobuki driver commands zero when control/cmd_vel is older than cmd_timeout_s
# (0.2 s), so a laptop that crashes, hangs or loses the link stops the robot; the follower stops
# on bumper, cliff and wheel drop, and when robot/pose is stale (no mocap and no odometry pose).
domain_id: 0
cyclone_config: cyclone_lab.xml        # EDIT the interface name in it (see README "Networks")
processes:
  robot:
    host: robot                        # EDIT: hostname of the computer on the Kobuki
    threads: 2
    components:
      camera:
        type: airpath_vision::Camera
        params:
          source: v4l2                 # a UVC webcam through OpenCV's V4L2 backend
          device: "0"                  # EDIT: /dev/video0 (an index N or a device path)
          width_px: 640                # requested capture size; the camera may round it
          height_px: 480
          fps: 30                      # requested frame rate, Hz
          exposure: -1                 # < 0: automatic; a fixed value stops the colour drifting
      kobuki_driver:
        type: airpath_kobuki::KobukiDriver
        params:
          device: /dev/kobuki          # the udev symlink of kobuki_ftdi (or /dev/ttyUSB0)
          cmd_timeout_s: 0.2           # zero velocity when no fresh command came within this, s
          max_v_m_s: 0.7               # Kobuki spec limits (kobuki.md section 4)
          max_w_rad_s: 3.141592653589793
          use_gyro_heading: true       # heading from the factory-calibrated gyro, not the wheels
      pose_fusion:
        type: airpath_mocap::PoseFusion
        params:
          rigid_body_id: 1             # EDIT: streaming id of the robot's rigid body in Motive
          body_to_base_x_m: 0.0        # EDIT: base_link in the rigid body frame, if the markers'
          body_to_base_y_m: 0.0        #       pivot is not the robot's centre (m, rad)
          body_to_base_yaw_rad: 0.0
          mocap_latency_s: 0.0         # latency NatNet does not report (airpath calibrate)
      odometry_pose:
        type: airpath_mocap::OdometryPose   # fallback pose while mocap is out
  mocap:
    host: laptop                       # EDIT: the machine on Motive's network
    threads: 2
    components:
      natnet_client:
        type: airpath_mocap::NatnetClient
        params:
          server_address: 192.168.1.10 # EDIT: Motive's "Local Interface" address
          local_address: 192.168.1.20  # EDIT: this machine's address on that network
          transport: multicast         # as set in Motive's streaming pane (multicast or unicast)
          multicast_group: 239.255.42.99   # Motive's default
          axes: "x,-z,y"               # Motive is Y up; map is Z up (converted here only)
  laptop:
    host: laptop                       # EDIT: hostname of the laptop
    threads: 2
    components:
      blob_detector:
        type: airpath_vision::BlobDetector
        params:
          hsv_lo: [45, 100, 70]        # EDIT for your object: OpenCV HSV (H 0-180), lower bound
          hsv_hi: [75, 255, 255]       #   upper bound; `airpath detect --debug-dir` shows masks
          min_area_px: 50              # smaller blobs are noise
      gesture_segmenter:
        type: airpath_vision::GestureSegmenter
        params:
          start_frames: 3              # frames with the object seen before a stroke starts
          end_timeout_s: 0.5           # object gone this long ends the stroke, s
          min_points: 10               # shorter strokes are rejected with a warning
      planner:
        type: airpath_planning::Planner
        params:
          fit_size_m: 1.5              # the drawing's larger side on the floor, m
          anchor: robot                # the path starts at the robot; the drawing's up = its heading
          mirror: true                 # the camera faces the person drawing
      path_follower:
        type: airpath_control::PathFollower
        params:
          pose_timeout_s: 0.2          # zero command when robot/pose is older than this, s
      evaluator:
        type: airpath_eval::Evaluator
        params:
          actual_source: pose          # no ground truth on hardware: the fused pose
