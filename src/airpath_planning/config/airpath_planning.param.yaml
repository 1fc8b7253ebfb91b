# Parameters of airpath_planning::Planner with their defaults (`airpath components` lists them).
# Copy the keys you change into the `params:` map of the instance in a deploy file.
parametrisation: chord        # uniform | chord | centripetal (chord: no near-cusps on uneven strokes)
min_point_spacing_px: 1.0     # drop image points closer than this to the previous one
scaling: fit                  # fit: larger side of the drawing becomes fit_size_m; fixed: scale_m_per_px
fit_size_m: 1.0
scale_m_per_px: 0.002
mirror: true                  # the camera faces the user
anchor: robot                 # robot: start at robot/pose, drawing's up = robot heading; fixed: below
fixed_x_m: 0.0
fixed_y_m: 0.0
fixed_yaw_rad: 0.0
pose_max_age_s: 0.5
rest_v_m_s: 0.005             # anchor robot: a pose faster than this moves (the follower brakes for a new gesture): hold the stroke
rest_w_rad_s: 0.02            # ... or turning faster than this (odometry's gyro noise: 0.05 deg/s)
rest_timeout_s: 3.0           # plan a held stroke anyway after this long (0: never hold); braking from 0.7 m/s takes 1.2 s
robot_id: -1                  # -1: the newest pose of any robot
spacing_m: 0.005              # arc-length step of the trajectory
arc_length_subdivisions: 16
v_max_m_s: 0.7                # Kobuki limits: ../shared/reference/kobuki.md section 4
w_max_rad_s: 3.141592653589793
a_lat_max_m_s2: 0.5
a_accel_m_s2: 0.5
a_decel_m_s2: 0.6
curvature_margin: 0.8
