# Square: a 5 m x 5 m paved area (corners (0,0) and (5,5)) for the convergence experiment
# (thesis 5.5.3), surrounded 3-4 m away by textured walls and boards (photographs of facades and
# park scenes, rich in STAR/BRIEF landmarks), some trees and the park backdrop.
name: square
ground:
  texture: textures/grass.jpg
  texture_size_m: 1.0
  label: grass
  resolution_m: 0.02
  bounds_m: [-12, -12, 17, 17]
  max_distance_m: 60
regions:
  - name: area
    shape: polygon
    label: plaza
    texture: textures/floor.jpg
    texture_size_m: 1.2
    points: [[-0.5, -0.5], [5.5, -0.5], [5.5, 5.5], [-0.5, 5.5]]
objects:
  - name: panel_0
    shape: wall
    from: [-4.00, -4.00]
    to: [-1.00, -4.00]
    bottom_m: 0.0
    top_m: 2.5
    texture: textures/facade_a.jpg
  - name: panel_1
    shape: wall
    from: [-0.75, -4.00]
    to: [2.25, -4.00]
    bottom_m: 0.2
    top_m: 1.9
    texture: textures/poster_a.jpg
  - name: panel_2
    shape: wall
    from: [2.50, -4.00]
    to: [5.50, -4.00]
    bottom_m: 0.0
    top_m: 2.5
    texture: textures/facade_c.jpg
  - name: panel_3
    shape: wall
    from: [5.75, -4.00]
    to: [8.75, -4.00]
    bottom_m: 0.0
    top_m: 2.5
    texture: textures/stone_wall.jpg
  - name: panel_4
    shape: wall
    from: [9.00, -4.00]
    to: [9.00, -1.00]
    bottom_m: 0.2
    top_m: 1.9
    texture: textures/poster_d.jpg
  - name: panel_5
    shape: wall
    from: [9.00, -0.75]
    to: [9.00, 2.25]
    bottom_m: 0.0
    top_m: 2.5
    texture: textures/facade_b.jpg
  - name: panel_6
    shape: wall
    from: [9.00, 2.50]
    to: [9.00, 5.50]
    bottom_m: 0.2
    top_m: 1.9
    texture: textures/poster_b.jpg
  - name: panel_7
    shape: wall
    from: [9.00, 5.75]
    to: [9.00, 8.75]
    bottom_m: 0.2
    top_m: 1.9
    texture: textures/poster_c.jpg
  - name: panel_8
    shape: wall
    from: [9.00, 9.00]
    to: [6.00, 9.00]
    bottom_m: 0.0
    top_m: 2.5
    texture: textures/facade_a.jpg
  - name: panel_9
    shape: wall
    from: [5.75, 9.00]
    to: [2.75, 9.00]
    bottom_m: 0.2
    top_m: 1.9
    texture: textures/poster_a.jpg
  - name: panel_10
    shape: wall
    from: [2.50, 9.00]
    to: [-0.50, 9.00]
    bottom_m: 0.0
    top_m: 2.5
    texture: textures/facade_c.jpg
  - name: panel_11
    shape: wall
    from: [-0.75, 9.00]
    to: [-3.75, 9.00]
    bottom_m: 0.0
    top_m: 2.5
    texture: textures/stone_wall.jpg
  - name: panel_12
    shape: wall
    from: [-4.00, 9.00]
    to: [-4.00, 6.00]
    bottom_m: 0.2
    top_m: 1.9
    texture: textures/poster_d.jpg
  - name: panel_13
    shape: wall
    from: [-4.00, 5.75]
    to: [-4.00, 2.75]
    bottom_m: 0.0
    top_m: 2.5
    texture: textures/facade_b.jpg
  - name: panel_14
    shape: wall
    from: [-4.00, 2.50]
    to: [-4.00, -0.50]
    bottom_m: 0.2
    top_m: 1.9
    texture: textures/poster_b.jpg
  - name: panel_15
    shape: wall
    from: [-4.00, -0.75]
    to: [-4.00, -3.75]
    bottom_m: 0.2
    top_m: 1.9
    texture: textures/poster_c.jpg
  - name: tree_0
    shape: tree
    center: [-6.0, 2.0]
    trunk_radius_m: 0.15
    trunk_height_m: 2.0
    crown_radius_m: 1.6
    crown_top_m: 6.5
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_1
    shape: tree
    center: [11.0, 3.0]
    trunk_radius_m: 0.15
    trunk_height_m: 2.0
    crown_radius_m: 1.6
    crown_top_m: 6.5
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_2
    shape: tree
    center: [2.0, 11.5]
    trunk_radius_m: 0.15
    trunk_height_m: 2.0
    crown_radius_m: 1.6
    crown_top_m: 6.5
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_3
    shape: tree
    center: [2.5, -6.5]
    trunk_radius_m: 0.15
    trunk_height_m: 2.0
    crown_radius_m: 1.6
    crown_top_m: 6.5
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_4
    shape: tree
    center: [-7.0, -7.0]
    trunk_radius_m: 0.15
    trunk_height_m: 2.0
    crown_radius_m: 1.6
    crown_top_m: 6.5
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
  - name: tree_5
    shape: tree
    center: [12.0, 12.0]
    trunk_radius_m: 0.15
    trunk_height_m: 2.0
    crown_radius_m: 1.6
    crown_top_m: 6.5
    trunk_texture: textures/bark.jpg
    crown_texture: textures/foliage.jpg
sky:
  zenith_rgb: [120, 165, 225]
  horizon_rgb: [215, 225, 240]
  backdrop:
    textures: [textures/park_c.jpg, textures/park_d.jpg, textures/park_a.jpg, textures/park_b.jpg]
    bottom_deg: -2
    top_deg: 22
light:
  brightness: 1.0
  changes:
    - {time_s: 200, brightness: 0.85, temperature_k: 5800}
    - {time_s: 400, brightness: 1.05, temperature_k: 6800}
  sun: {azimuth_deg: 200, elevation_deg: 45, shadow_darkness: 0.3}
  clouds: {strength: 0.2, scale_m: 12, velocity_mps: [0.5, -0.4]}
noise:
  sigma: 2.0
  vignetting: 0.15
start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0}
