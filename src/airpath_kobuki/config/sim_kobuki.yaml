# The simulated Kobuki on a pty and the unchanged driver on the same process:
#   airpath run $(prefix)/share/airpath_kobuki/config/sim_kobuki.yaml
#   airpath topic echo robot/odometry
# The simulator is listed first so it is stopped last: the driver's final zero command still
# reaches it.
domain_id: 42
processes:
  robot:
    host: localhost
    threads: 2
    components:
      sim_kobuki:
        type: airpath_kobuki::SimKobuki
        params: {pty_link: /tmp/airpath/kobuki}
      kobuki_driver:
        type: airpath_kobuki::KobukiDriver
        params: {device: /tmp/airpath/kobuki}
