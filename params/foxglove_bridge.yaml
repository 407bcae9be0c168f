# The Foxglove WebSocket bridge alone, beside any other executor on the same domain (it discovers
# every topic of every executor and host): open Foxglove or Lichtblick, "Open connection" ->
# "Foxglove WebSocket" -> ws://127.0.0.1:8765, or the operator page at http://127.0.0.1:8765/.
#   build/bin/exabot_executor params/sim_park.yaml &          # anything on the domain
#   build/bin/exabot_executor params/foxglove_bridge.yaml
#   build/bin/exabot_executor params/foxglove_bridge.yaml --set foxglove_bridge.port=0   # a free port (logged)
# Alone it stamps messages with wall time. Put the same component entry into a composition with
# use_sim_time: true to get simulated time instead (capability `time`, TIME frames from /clock).
# Parameters (units, ranges): components/foxglove_bridge/README.md.
name: foxglove_bridge
threads: 2
transport: camera
components:
  - name: foxglove_bridge
    plugin: {library: exabot_foxglove_bridge_component, class: exabot::foxglove_bridge::FoxgloveBridge}
    parameters:
      port: 8765             # as Foxglove's own bridge; 0: a free port, logged
      # Loopback only: whoever reaches the port can drive the robot (client_publish_topics).
      # 0.0.0.0 for a phone or laptop on the robot's Wi-Fi.
      address: 127.0.0.1
      # What clients may publish: teleop (wins in cmd_mux), teach commands, the goal place.
      client_publish_topics: [/teleop/cmd_vel, /teach/command, /mission/goal]
      jpeg_quality: 80       # of each camera's T/compressed channel (Wi-Fi)
      client_queue_bytes: 16777216   # per client; a slow client loses its oldest messages
      client_queue_messages: 64
