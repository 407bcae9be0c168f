# Indoor route (thesis 5.5.1: 32 m, three corridors and a hall, Pabellon 1): four straight
# segments A (0,0)->(10,0), B (10,0)->(10,8), C (10,8)->(4,8) across a hall, D (4,8)->(4,16);
# 10 + 8 + 6 + 8 = 32 m. Corridors 2 m wide, walls 2.6 m high covered with photographs
# (facades, windows, posters of park scenes), a textured floor, ceiling-grey sky.
name: indoor_route
ground:
  texture: textures/floor.jpg
  texture_size_m: 1.0
  label: floor
  resolution_m: 0.02
  bounds_m: [-3, -3, 14, 19]
  max_distance_m: 40
objects:
  - name: wall_0
    shape: wall
    from: [-1.00, -1.00]
    to: [2.00, -1.00]
    top_m: 2.6
    texture: textures/facade_a.jpg
    texture_width_m: 1.6
  - name: wall_1
    shape: wall
    from: [2.00, -1.00]
    to: [5.00, -1.00]
    top_m: 2.6
    texture: textures/stone_wall.jpg
    texture_width_m: 1.6
  - name: wall_2
    shape: wall
    from: [5.00, -1.00]
    to: [8.00, -1.00]
    top_m: 2.6
    texture: textures/facade_c.jpg
    texture_width_m: 1.6
  - name: wall_3
    shape: wall
    from: [8.00, -1.00]
    to: [11.00, -1.00]
    top_m: 2.6
    texture: textures/facade_b.jpg
    texture_width_m: 1.6
  - name: wall_4
    shape: wall
    from: [-1.00, 1.00]
    to: [2.33, 1.00]
    top_m: 2.6
    texture: textures/facade_a.jpg
    texture_width_m: 1.6
  - name: wall_5
    shape: wall
    from: [2.33, 1.00]
    to: [5.67, 1.00]
    top_m: 2.6
    texture: textures/stone_wall.jpg
    texture_width_m: 1.6
  - name: wall_6
    shape: wall
    from: [5.67, 1.00]
    to: [9.00, 1.00]
    top_m: 2.6
    texture: textures/facade_c.jpg
    texture_width_m: 1.6
  - name: wall_7
    shape: wall
    from: [-1.00, -1.00]
    to: [-1.00, 1.00]
    top_m: 2.6
    texture: textures/facade_b.jpg
    texture_width_m: 1.6
  - name: wall_8
    shape: wall
    from: [11.00, -1.00]
    to: [11.00, 2.00]
    top_m: 2.6
    texture: textures/facade_a.jpg
    texture_width_m: 1.6
  - name: wall_9
    shape: wall
    from: [11.00, 2.00]
    to: [11.00, 5.00]
    top_m: 2.6
    texture: textures/stone_wall.jpg
    texture_width_m: 1.6
  - name: wall_10
    shape: wall
    from: [11.00, 5.00]
    to: [11.00, 8.00]
    top_m: 2.6
    texture: textures/facade_c.jpg
    texture_width_m: 1.6
  - name: wall_11
    shape: wall
    from: [11.00, 8.00]
    to: [11.00, 11.00]
    top_m: 2.6
    texture: textures/facade_b.jpg
    texture_width_m: 1.6
  - name: wall_12
    shape: wall
    from: [9.00, 1.00]
    to: [9.00, 3.50]
    top_m: 2.6
    texture: textures/facade_a.jpg
    texture_width_m: 1.6
  - name: wall_13
    shape: wall
    from: [9.00, 3.50]
    to: [9.00, 6.00]
    top_m: 2.6
    texture: textures/stone_wall.jpg
    texture_width_m: 1.6
  - name: wall_14
    shape: wall
    from: [2.00, 6.00]
    to: [5.50, 6.00]
    top_m: 2.6
    texture: textures/facade_c.jpg
    texture_width_m: 1.6
  - name: wall_15
    shape: wall
    from: [5.50, 6.00]
    to: [9.00, 6.00]
    top_m: 2.6
    texture: textures/facade_b.jpg
    texture_width_m: 1.6
  - name: wall_16
    shape: wall
    from: [2.00, 6.00]
    to: [2.00, 8.50]
    top_m: 2.6
    texture: textures/facade_a.jpg
    texture_width_m: 1.6
  - name: wall_17
    shape: wall
    from: [2.00, 8.50]
    to: [2.00, 11.00]
    top_m: 2.6
    texture: textures/stone_wall.jpg
    texture_width_m: 1.6
  - name: wall_18
    shape: wall
    from: [2.00, 11.00]
    to: [3.00, 11.00]
    top_m: 2.6
    texture: textures/facade_c.jpg
    texture_width_m: 1.6
  - name: wall_19
    shape: wall
    from: [5.00, 11.00]
    to: [8.00, 11.00]
    top_m: 2.6
    texture: textures/facade_b.jpg
    texture_width_m: 1.6
  - name: wall_20
    shape: wall
    from: [8.00, 11.00]
    to: [11.00, 11.00]
    top_m: 2.6
    texture: textures/facade_a.jpg
    texture_width_m: 1.6
  - name: wall_21
    shape: wall
    from: [3.00, 11.00]
    to: [3.00, 14.00]
    top_m: 2.6
    texture: textures/stone_wall.jpg
    texture_width_m: 1.6
  - name: wall_22
    shape: wall
    from: [3.00, 14.00]
    to: [3.00, 17.00]
    top_m: 2.6
    texture: textures/facade_c.jpg
    texture_width_m: 1.6
  - name: wall_23
    shape: wall
    from: [5.00, 11.00]
    to: [5.00, 14.00]
    top_m: 2.6
    texture: textures/facade_b.jpg
    texture_width_m: 1.6
  - name: wall_24
    shape: wall
    from: [5.00, 14.00]
    to: [5.00, 17.00]
    top_m: 2.6
    texture: textures/facade_a.jpg
    texture_width_m: 1.6
  - name: wall_25
    shape: wall
    from: [3.00, 17.00]
    to: [5.00, 17.00]
    top_m: 2.6
    texture: textures/stone_wall.jpg
    texture_width_m: 1.6
  - name: poster_0
    shape: wall
    from: [2.00, -0.95]
    to: [3.20, -0.95]
    bottom_m: 0.5
    top_m: 1.5
    texture: textures/poster_a.jpg
  - name: poster_1
    shape: wall
    from: [6.00, 0.95]
    to: [7.20, 0.95]
    bottom_m: 0.5
    top_m: 1.5
    texture: textures/park_b.jpg
  - name: poster_2
    shape: wall
    from: [10.95, 2.50]
    to: [10.95, 3.70]
    bottom_m: 0.5
    top_m: 1.5
    texture: textures/poster_c.jpg
  - name: poster_3
    shape: wall
    from: [9.05, 3.00]
    to: [9.05, 4.20]
    bottom_m: 0.5
    top_m: 1.5
    texture: textures/park_d.jpg
  - name: poster_4
    shape: wall
    from: [6.00, 10.95]
    to: [7.50, 10.95]
    bottom_m: 0.5
    top_m: 1.5
    texture: textures/poster_a.jpg
  - name: poster_5
    shape: wall
    from: [2.05, 7.50]
    to: [2.05, 9.00]
    bottom_m: 0.5
    top_m: 1.5
    texture: textures/park_b.jpg
  - name: poster_6
    shape: wall
    from: [3.05, 13.00]
    to: [3.05, 14.00]
    bottom_m: 0.5
    top_m: 1.5
    texture: textures/poster_c.jpg
  - name: poster_7
    shape: wall
    from: [4.95, 14.50]
    to: [4.95, 15.50]
    bottom_m: 0.5
    top_m: 1.5
    texture: textures/park_d.jpg
  - name: poster_8
    shape: wall
    from: [3.50, 16.95]
    to: [4.50, 16.95]
    bottom_m: 0.5
    top_m: 1.5
    texture: textures/poster_a.jpg
  - name: hall_column
    shape: cylinder
    center: [6.5, 9.8]
    radius_m: 0.25
    top_m: 2.6
    texture: textures/stone_wall.jpg
    texture_width_m: 1.6
sky:
  zenith_rgb: [200, 200, 195]
  horizon_rgb: [215, 215, 210]
light:
  brightness: 1.0
  temperature_k: 4500
  changes:
    - {time_s: 150, brightness: 0.9}
    - {time_s: 300, brightness: 1.0}
noise:
  sigma: 3.0
  vignetting: 0.2
start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0}
