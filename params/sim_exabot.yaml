# A simulated ExaBot (firmware emulator: thesis PID per motor, true pose, IR/sonar/bumpers)
# answering like the PC104 on UDP, and publishing its true pose on /sim/ground_truth, e.g.
#   build/bin/exabot_executor params/sim_exabot.yaml --set sim_exabot.port=17654 &
#   build/bin/exabot_executor params/exabot_udp.yaml --set robot_io.robot_address=127.0.0.1 \
#       --set robot_io.robot_port=17654
# Over a pseudo-terminal instead (robot_io with params/exabot_serial.yaml):
#   --set sim_exabot.transport=pty --set sim_exabot.pty_link=/tmp/exabot_pty
#   ... exabot_serial.yaml --set robot_io.device=/tmp/exabot_pty
name: sim_exabot
threads: 1
transport: default
components:
  - name: sim_exabot
    plugin: {library: exabot_sim_exabot_component, class: exabot::robot_io::SimExaBot}
    parameters:
      transport: udp
      bind_address: 0.0.0.0
      port: 7654
      world: ""
      right_wheel_scale: 1.0
      left_wheel_scale: 1.0
      track_width_scale: 1.0
      slip_stddev: 0.0
      ground_truth_rate_hz: 30.0
