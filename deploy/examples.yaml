# The example components in two processes on one machine: the talker says hello ten times a
# second, the listener ends the run (exit 0) once it has heard 20 messages, and `airpath run`
# then stops the talker.
#
#   airpath run deploy/examples.yaml
#   airpath run deploy/examples.yaml --set talker.period_s=0.5 --duration 10
#   airpath run deploy/examples.yaml --process talker     # one process in this terminal
domain_id: 42
cyclone_config: cyclone_lo.xml
processes:
  talker:
    host: localhost
    threads: 1
    components:
      talker:
        type: airpath_examples::Talker
        params: {period_s: 0.1, text: hello}
        remap: {chatter: demo/chatter}
        qos: {chatter: {depth: 20}}
  listener:
    components:
      listener:
        type: airpath_examples::Listener
        params: {expected_count: 20}
        remap: {chatter: demo/chatter}
