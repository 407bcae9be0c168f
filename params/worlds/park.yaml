# Park: a gravel path loop (10 m x 7 m semi-axes, 1.6 m wide) through grass, a spur to an
# open paved plaza (9 m across) east of the loop with boards, walls and trees around it, trees
# along the loop, the Stromovka park photographs as a backdrop at the horizon.
# Textures: crops of /work/shared/data photographs (see textures/SOURCES.md).
name: park
ground:
  texture: textures/grass.jpg
  texture_size_m: 1.0
  label: grass
  resolution_m: 0.02
  bounds_m: [-25, -25, 30, 25]
  max_distance_m: 60
regions:
  - name: loop
    shape: polyline
    label: path
    closed: true
    width_m: 1.6
    edge_noise_m: 0.12
    texture: textures/gravel.jpg
    texture_size_m: 1.0
    points: [[10.00, 0.00], [9.75, 1.56], [9.01, 3.04], [7.82, 4.36], [6.23, 5.47], [4.34, 6.31], [2.23, 6.82], [0.00, 7.00], [-2.23, 6.82], [-4.34, 6.31], [-6.23, 5.47], [-7.82, 4.36], [-9.01, 3.04], [-9.75, 1.56], [-10.00, 0.00], [-9.75, -1.56], [-9.01, -3.04], [-7.82, -4.36], [-6.23, -5.47], [-4.34, -6.31], [-2.23, -6.82], [-0.00, -7.00], [2.23, -6.82], [4.34, -6.31], [6.23, -5.47], [7.82, -4.36], [9.01, -3.04], [9.75, -1.56]]
  - name: spur
    shape: polyline
    label: path
    width_m: 1.4
    edge_noise_m: 0.1
    texture: textures/gravel.jpg
    texture_size_m: 1.0
    points: [[9.8, 0.0], [13.0, 0.0]]
  - name: plaza
    shape: polygon
    label: plaza
    texture: textures/floor.jpg
    texture_size_m: 1.2
    points: [[21.16, 1.72], [18.72, 4.16], [15.28, 4.16], [12.84, 1.72], [12.84, -1.72], [15.28, -4.16], [18.72, -4.16], [21.16, -1.72]]
objects:
  - name: board_0
    shape: wall
    from: [18.86, -6.43]
    to: [21.64, -4.83]
    bottom_m: 0.00
    top_m: 2.60
    texture: textures/facade_a.jpg
  - name: board_1
    shape: wall
    from: [22.56, -3.73]
    to: [23.66, -0.72]
    bottom_m: 0.30
    top_m: 1.80
    texture: textures/poster_b.jpg
  - name: board_2
    shape: wall
    from: [23.66, 0.72]
    to: [22.56, 3.73]
    bottom_m: 0.00
    top_m: 2.60
    texture: textures/stone_wall.jpg
  - name: board_3
    shape: wall
    from: [21.64, 4.83]
    to: [18.86, 6.43]
    bottom_m: 0.00
    top_m: 2.60
    texture: textures/facade_c.jpg
  - name: board_4
    shape: wall
    from: [17.45, 6.68]
    to: [14.30, 6.12]
    bottom_m: 0.30
    top_m: 1.80
    texture: textures/poster_c.jpg
  - name: board_5
    shape: wall
    from: [14.30, -6.12]
    to: [17.45, -6.68]
    bottom_m: 0.00
    top_m: 2.60
    texture: textures/facade_b.jpg
  - name: north_wall
    shape: wall
    from: [-18, 14]
    to: [6, 14]
    top_m: 2.2
    texture: textures/stone_wall.jpg
    texture_width_m: 2.5
  - name: kiosk
    shape: cylinder
    center: [-4, 0]
    radius_m: 0.8
    top_m: 2.8
    texture: textures/facade_b.jpg
    texture_width_m: 2.5
  - name: tree_0
    shape: tree
    center: [7.06, 0.90]
    trunk_radius_m: 0.12
    trunk_height_m: 1.8
    crown_radius_m: 1.4
    crown_top_m: 6.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/hedge.jpg
  - name: tree_1
    shape: tree
    center: [10.20, 5.71]
    trunk_radius_m: 0.15
    trunk_height_m: 2.1
    crown_radius_m: 1.7
    crown_top_m: 7.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_2
    shape: tree
    center: [3.28, 4.05]
    trunk_radius_m: 0.18
    trunk_height_m: 2.4
    crown_radius_m: 2.0
    crown_top_m: 8.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/hedge.jpg
  - name: tree_3
    shape: tree
    center: [0.31, 9.45]
    trunk_radius_m: 0.12
    trunk_height_m: 2.7
    crown_radius_m: 1.4
    crown_top_m: 9.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_4
    shape: tree
    center: [-2.96, 4.15]
    trunk_radius_m: 0.15
    trunk_height_m: 1.8
    crown_radius_m: 1.7
    crown_top_m: 10.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/hedge.jpg
  - name: tree_5
    shape: tree
    center: [-9.81, 6.07]
    trunk_radius_m: 0.18
    trunk_height_m: 2.1
    crown_radius_m: 2.0
    crown_top_m: 6.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_6
    shape: tree
    center: [-6.98, 1.12]
    trunk_radius_m: 0.12
    trunk_height_m: 2.4
    crown_radius_m: 1.4
    crown_top_m: 7.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/hedge.jpg
  - name: tree_7
    shape: tree
    center: [-12.54, -1.88]
    trunk_radius_m: 0.15
    trunk_height_m: 2.7
    crown_radius_m: 1.7
    crown_top_m: 8.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_8
    shape: tree
    center: [-5.74, -2.75]
    trunk_radius_m: 0.18
    trunk_height_m: 1.8
    crown_radius_m: 2.0
    crown_top_m: 9.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/hedge.jpg
  - name: tree_9
    shape: tree
    center: [-5.83, -8.41]
    trunk_radius_m: 0.12
    trunk_height_m: 2.1
    crown_radius_m: 1.4
    crown_top_m: 10.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_10
    shape: tree
    center: [-0.18, -4.55]
    trunk_radius_m: 0.15
    trunk_height_m: 2.4
    crown_radius_m: 1.7
    crown_top_m: 6.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/hedge.jpg
  - name: tree_11
    shape: tree
    center: [5.27, -8.61]
    trunk_radius_m: 0.18
    trunk_height_m: 2.7
    crown_radius_m: 2.0
    crown_top_m: 7.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_12
    shape: tree
    center: [5.52, -2.92]
    trunk_radius_m: 0.12
    trunk_height_m: 1.8
    crown_radius_m: 1.4
    crown_top_m: 8.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/hedge.jpg
  - name: tree_13
    shape: tree
    center: [12.41, -2.33]
    trunk_radius_m: 0.15
    trunk_height_m: 2.1
    crown_radius_m: 1.7
    crown_top_m: 9.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_14
    shape: tree
    center: [6.00, -2.50]
    trunk_radius_m: 0.18
    trunk_height_m: 2.4
    crown_radius_m: 2.0
    crown_top_m: 10.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/hedge.jpg
  - name: tree_15
    shape: tree
    center: [-7.00, 2.00]
    trunk_radius_m: 0.12
    trunk_height_m: 2.7
    crown_radius_m: 1.4
    crown_top_m: 6.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_16
    shape: tree
    center: [20.00, 7.00]
    trunk_radius_m: 0.15
    trunk_height_m: 1.8
    crown_radius_m: 1.7
    crown_top_m: 7.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/hedge.jpg
  - name: tree_17
    shape: tree
    center: [22.00, -6.00]
    trunk_radius_m: 0.18
    trunk_height_m: 2.1
    crown_radius_m: 2.0
    crown_top_m: 8.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_18
    shape: tree
    center: [-15.00, -10.00]
    trunk_radius_m: 0.12
    trunk_height_m: 2.4
    crown_radius_m: 1.4
    crown_top_m: 9.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/hedge.jpg
  - name: tree_19
    shape: tree
    center: [-12.00, 10.00]
    trunk_radius_m: 0.15
    trunk_height_m: 2.7
    crown_radius_m: 1.7
    crown_top_m: 10.0
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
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
    - {time_s: 120, brightness: 0.8, temperature_k: 5500}
    - {time_s: 240, brightness: 1.1, contrast: 1.1, temperature_k: 7000}
  sun: {azimuth_deg: 135, elevation_deg: 40, shadow_darkness: 0.35}
  clouds: {strength: 0.25, scale_m: 10, velocity_mps: [0.8, 0.3]}
noise:
  sigma: 2.0
  vignetting: 0.15
start: {x_m: 10.0, y_m: 0.0, yaw_deg: 90}
