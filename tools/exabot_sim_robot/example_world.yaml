# A 4 m x 2 m room with a pillar, for exabot_sim_robot --world (metres, world frame).
obstacles:
  - {type: segment, x0: -1.0, y0: -1.0, x1: 3.0, y1: -1.0}
  - {type: segment, x0: 3.0, y0: -1.0, x1: 3.0, y1: 1.0}
  - {type: segment, x0: 3.0, y0: 1.0, x1: -1.0, y1: 1.0}
  - {type: segment, x0: -1.0, y0: 1.0, x1: -1.0, y1: -1.0}
  - {type: circle, x: 1.5, y: 0.4, radius: 0.1}
