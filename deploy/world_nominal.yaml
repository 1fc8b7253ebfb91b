# The nominal simulated world for deploy/sim.yaml: the simulated Kobuki and Motive exactly as the
# driver, pose fusion and follower assume them (the components' own defaults: 0.1 s dead time,
# 0.04 s wheel lag, 230 mm track, exact wheels and gyro, the rigid body on base_link). For tests
# and comparisons that need the model and the world to agree:
#   airpath run deploy/sim.yaml --params-file deploy/world_nominal.yaml
sim_kobuki:
  latency_s: 0.1
  latency_jitter_s: 0.0
  wheel_lag_s: 0.04
  left_wheel_scale: 1.0
  right_wheel_scale: 1.0
  wheel_base_m: 0.23
  slip_fraction: 0.0
  gyro_scale: 1.0
sim_motive:
  body_to_base_x_m: 0.0
  body_to_base_y_m: 0.0
  body_to_base_yaw_rad: 0.0
