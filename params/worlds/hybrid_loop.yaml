# Hybrid loop (thesis 7.4: a 68 m indoor/outdoor loop, tools/experiment/README.md): the route is
# path A (gravel, S (0,0) -> P1 (19,0), 19 m east) -> the plaza (open asphalt area, three
# turn-move legs P1 -> Q1 (23,0) -> Q2 (23,8) -> P2 (19,8), 16 m) -> path B (gravel, P2 -> P3
# (1.5,8), 17.5 m west) -> the hall (indoor floor with walls, doorways at y 0 and y 8 in its east
# wall; legs P3 -> Q3 (-3,8) -> Q4 (-3,0) -> S, 15.5 m) -> back to S facing path A:
# 19 + 16 + 17.5 + 15.5 = 68 m. Both paths 1.6 m wide with gentle bends (+-0.3 m), through grass
# with trees; the plaza ringed by boards and facades, the hall by photographed walls and posters.
# The experiments name the places start (S), plaza_sw (P1), plaza_se (Q1), plaza_ne (Q2),
# plaza_nw (P2), hall_door (P3), hall_nw (Q3), hall_sw (Q4).
# Textures: crops of /work/shared/data photographs (see textures/SOURCES.md).
name: hybrid_loop
ground:
  texture: textures/grass.jpg
  texture_size_m: 1.0
  label: grass
  resolution_m: 0.02
  bounds_m: [-14, -12, 36, 22]
  max_distance_m: 50
regions:
  - name: hall_floor
    shape: polygon
    label: floor
    edge_noise_m: 0.0
    texture: textures/floor.jpg
    texture_size_m: 1.0
    points: [[-6.20, -2.70], [-0.40, -2.70], [-0.40, 10.70], [-6.20, 10.70]]
  - name: plaza
    shape: polygon
    label: plaza
    edge_noise_m: 0.05
    texture: textures/floor.jpg
    texture_size_m: 1.2
    points: [[19.80, -2.50], [27.50, -2.50], [27.50, 10.50], [19.80, 10.50]]
  - name: path_a
    shape: polyline
    label: path
    width_m: 1.6
    edge_noise_m: 0.12
    texture: textures/gravel.jpg
    texture_size_m: 1.0
    points: [[-0.50, 0.00], [4.00, 0.25], [9.00, -0.20], [14.00, 0.30], [17.50, 0.00], [20.40, 0.00]]
  - name: path_b
    shape: polyline
    label: path
    width_m: 1.6
    edge_noise_m: 0.12
    texture: textures/gravel.jpg
    texture_size_m: 1.0
    points: [[20.40, 8.00], [17.00, 8.00], [13.00, 8.30], [8.00, 7.75], [4.00, 8.20], [1.50, 8.00], [-0.50, 8.00]]
objects:
  - name: hall_wall_0
    shape: wall
    from: [-6.20, -2.70]
    to: [-3.30, -2.70]
    top_m: 2.60
    texture: textures/facade_a.jpg
    texture_width_m: 1.6
  - name: hall_wall_1
    shape: wall
    from: [-3.30, -2.70]
    to: [-0.40, -2.70]
    top_m: 2.60
    texture: textures/stone_wall.jpg
    texture_width_m: 1.6
  - name: hall_wall_2
    shape: wall
    from: [-6.20, 10.70]
    to: [-3.30, 10.70]
    top_m: 2.60
    texture: textures/facade_c.jpg
    texture_width_m: 1.6
  - name: hall_wall_3
    shape: wall
    from: [-3.30, 10.70]
    to: [-0.40, 10.70]
    top_m: 2.60
    texture: textures/facade_b.jpg
    texture_width_m: 1.6
  - name: hall_wall_4
    shape: wall
    from: [-6.20, -2.70]
    to: [-6.20, 0.65]
    top_m: 2.60
    texture: textures/facade_a.jpg
    texture_width_m: 1.6
  - name: hall_wall_5
    shape: wall
    from: [-6.20, 0.65]
    to: [-6.20, 4.00]
    top_m: 2.60
    texture: textures/stone_wall.jpg
    texture_width_m: 1.6
  - name: hall_wall_6
    shape: wall
    from: [-6.20, 4.00]
    to: [-6.20, 7.35]
    top_m: 2.60
    texture: textures/facade_c.jpg
    texture_width_m: 1.6
  - name: hall_wall_7
    shape: wall
    from: [-6.20, 7.35]
    to: [-6.20, 10.70]
    top_m: 2.60
    texture: textures/facade_b.jpg
    texture_width_m: 1.6
  - name: hall_wall_8
    shape: wall
    from: [-0.40, -2.70]
    to: [-0.40, -1.10]
    top_m: 2.60
    texture: textures/facade_a.jpg
    texture_width_m: 1.6
  - name: hall_wall_9
    shape: wall
    from: [-0.40, 1.10]
    to: [-0.40, 4.00]
    top_m: 2.60
    texture: textures/stone_wall.jpg
    texture_width_m: 1.6
  - name: hall_wall_10
    shape: wall
    from: [-0.40, 4.00]
    to: [-0.40, 6.90]
    top_m: 2.60
    texture: textures/facade_c.jpg
    texture_width_m: 1.6
  - name: hall_wall_11
    shape: wall
    from: [-0.40, 9.10]
    to: [-0.40, 10.70]
    top_m: 2.60
    texture: textures/facade_b.jpg
    texture_width_m: 1.6
  - name: hall_poster_0
    shape: wall
    from: [-6.15, 1.00]
    to: [-6.15, 2.40]
    bottom_m: 0.50
    top_m: 1.60
    texture: textures/poster_a.jpg
  - name: hall_poster_1
    shape: wall
    from: [-6.15, 5.50]
    to: [-6.15, 6.90]
    bottom_m: 0.50
    top_m: 1.60
    texture: textures/park_b.jpg
  - name: hall_poster_2
    shape: wall
    from: [-5.20, -2.65]
    to: [-3.80, -2.65]
    bottom_m: 0.50
    top_m: 1.60
    texture: textures/poster_c.jpg
  - name: hall_poster_3
    shape: wall
    from: [-2.60, -2.65]
    to: [-1.40, -2.65]
    bottom_m: 0.50
    top_m: 1.60
    texture: textures/park_d.jpg
  - name: hall_poster_4
    shape: wall
    from: [-5.00, 10.65]
    to: [-3.60, 10.65]
    bottom_m: 0.50
    top_m: 1.60
    texture: textures/poster_b.jpg
  - name: hall_poster_5
    shape: wall
    from: [-2.40, 10.65]
    to: [-1.20, 10.65]
    bottom_m: 0.50
    top_m: 1.60
    texture: textures/poster_d.jpg
  - name: hall_poster_6
    shape: wall
    from: [-0.45, 3.00]
    to: [-0.45, 4.40]
    bottom_m: 0.50
    top_m: 1.60
    texture: textures/poster_a.jpg
  - name: hall_column
    shape: cylinder
    center: [-4.6, 4.0]
    radius_m: 0.3
    top_m: 2.6
    texture: textures/stone_wall.jpg
    texture_width_m: 1.6
  - name: board_0
    shape: wall
    from: [20.50, -6.00]
    to: [23.50, -6.00]
    top_m: 2.60
    texture: textures/facade_a.jpg
  - name: board_1
    shape: wall
    from: [24.00, -6.00]
    to: [27.00, -5.00]
    bottom_m: 0.30
    top_m: 1.80
    texture: textures/poster_b.jpg
  - name: board_2
    shape: wall
    from: [30.50, -3.00]
    to: [30.50, 0.50]
    top_m: 2.60
    texture: textures/stone_wall.jpg
  - name: board_3
    shape: wall
    from: [30.50, 1.00]
    to: [30.50, 4.50]
    bottom_m: 0.30
    top_m: 1.80
    texture: textures/poster_c.jpg
  - name: board_4
    shape: wall
    from: [30.50, 5.00]
    to: [30.50, 8.50]
    top_m: 2.60
    texture: textures/facade_c.jpg
  - name: board_5
    shape: wall
    from: [29.50, 11.50]
    to: [27.00, 13.50]
    bottom_m: 0.30
    top_m: 1.80
    texture: textures/poster_a.jpg
  - name: board_6
    shape: wall
    from: [26.50, 14.00]
    to: [23.00, 14.00]
    top_m: 2.60
    texture: textures/facade_b.jpg
  - name: board_7
    shape: wall
    from: [18.00, 12.00]
    to: [15.50, 11.00]
    bottom_m: 0.30
    top_m: 1.80
    texture: textures/poster_d.jpg
  - name: north_wall
    shape: wall
    from: [-8, 16]
    to: [16, 16]
    top_m: 2.2
    texture: textures/stone_wall.jpg
    texture_width_m: 2.5
  - name: kiosk
    shape: cylinder
    center: [10.0, 4.0]
    radius_m: 0.8
    top_m: 2.8
    texture: textures/facade_b.jpg
    texture_width_m: 2.5
  - name: tree_0
    shape: tree
    center: [3.00, 3.00]
    trunk_radius_m: 0.12
    trunk_height_m: 1.8
    crown_radius_m: 1.4
    crown_top_m: 6.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/hedge.jpg
  - name: tree_1
    shape: tree
    center: [7.00, 2.40]
    trunk_radius_m: 0.15
    trunk_height_m: 2.1
    crown_radius_m: 1.7
    crown_top_m: 7.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_2
    shape: tree
    center: [14.00, 2.60]
    trunk_radius_m: 0.18
    trunk_height_m: 2.4
    crown_radius_m: 2.0
    crown_top_m: 8.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/hedge.jpg
  - name: tree_3
    shape: tree
    center: [16.50, 5.20]
    trunk_radius_m: 0.12
    trunk_height_m: 2.7
    crown_radius_m: 1.4
    crown_top_m: 9.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_4
    shape: tree
    center: [5.00, 5.60]
    trunk_radius_m: 0.15
    trunk_height_m: 1.8
    crown_radius_m: 1.7
    crown_top_m: 10.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/hedge.jpg
  - name: tree_5
    shape: tree
    center: [12.50, 5.80]
    trunk_radius_m: 0.18
    trunk_height_m: 2.1
    crown_radius_m: 2.0
    crown_top_m: 6.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_6
    shape: tree
    center: [2.00, -3.20]
    trunk_radius_m: 0.12
    trunk_height_m: 2.4
    crown_radius_m: 1.4
    crown_top_m: 7.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/hedge.jpg
  - name: tree_7
    shape: tree
    center: [8.00, -3.60]
    trunk_radius_m: 0.15
    trunk_height_m: 2.7
    crown_radius_m: 1.7
    crown_top_m: 8.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_8
    shape: tree
    center: [13.00, -3.00]
    trunk_radius_m: 0.18
    trunk_height_m: 1.8
    crown_radius_m: 2.0
    crown_top_m: 9.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/hedge.jpg
  - name: tree_9
    shape: tree
    center: [17.00, -3.40]
    trunk_radius_m: 0.12
    trunk_height_m: 2.1
    crown_radius_m: 1.4
    crown_top_m: 10.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_10
    shape: tree
    center: [6.00, 11.00]
    trunk_radius_m: 0.15
    trunk_height_m: 2.4
    crown_radius_m: 1.7
    crown_top_m: 6.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/hedge.jpg
  - name: tree_11
    shape: tree
    center: [11.00, 11.40]
    trunk_radius_m: 0.18
    trunk_height_m: 2.7
    crown_radius_m: 2.0
    crown_top_m: 7.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_12
    shape: tree
    center: [15.00, 10.80]
    trunk_radius_m: 0.12
    trunk_height_m: 1.8
    crown_radius_m: 1.4
    crown_top_m: 8.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/hedge.jpg
  - name: tree_13
    shape: tree
    center: [2.50, 11.50]
    trunk_radius_m: 0.15
    trunk_height_m: 2.1
    crown_radius_m: 1.7
    crown_top_m: 9.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_14
    shape: tree
    center: [29.00, -8.00]
    trunk_radius_m: 0.18
    trunk_height_m: 2.4
    crown_radius_m: 2.0
    crown_top_m: 10.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/hedge.jpg
  - name: tree_15
    shape: tree
    center: [21.00, 15.00]
    trunk_radius_m: 0.12
    trunk_height_m: 2.7
    crown_radius_m: 1.4
    crown_top_m: 6.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_16
    shape: tree
    center: [-9.00, 4.00]
    trunk_radius_m: 0.15
    trunk_height_m: 1.8
    crown_radius_m: 1.7
    crown_top_m: 7.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/hedge.jpg
  - name: tree_17
    shape: tree
    center: [-9.50, 12.00]
    trunk_radius_m: 0.18
    trunk_height_m: 2.1
    crown_radius_m: 2.0
    crown_top_m: 8.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_18
    shape: tree
    center: [-8.50, -5.00]
    trunk_radius_m: 0.12
    trunk_height_m: 2.4
    crown_radius_m: 1.4
    crown_top_m: 9.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/hedge.jpg
sky:
  zenith_rgb: [120, 165, 225]
  horizon_rgb: [215, 225, 240]
  backdrop:
    textures: [textures/park_a.jpg, textures/park_b.jpg, textures/park_c.jpg, textures/park_d.jpg]
    bottom_deg: -2
    top_deg: 22
light:
  brightness: 1.0
  contrast: 1.0
  temperature_k: 6500
  changes:
    - {time_s: 300, brightness: 0.9, temperature_k: 6000}
    - {time_s: 600, brightness: 1.05, temperature_k: 6800}
  sun: {azimuth_deg: 135, elevation_deg: 40, shadow_darkness: 0.35}
  clouds: {strength: 0.2, scale_m: 10, velocity_mps: [0.8, 0.3]}
noise:
  sigma: 2.0
  vignetting: 0.15
start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0}
