# The example robot of Merlet (2004), section 3.2, in metres: the paper's numbers / 100.
# Anchors A_i on the base (two triangles at Z = +1.5 and Z = -1.5), attachments B_i on a
# planar hexagon of radius 0.3 around C, wire lengths between 1.0 and 5.0.
# The end-effector (section 4) is a hexagonal plate 0.02 thick whose six vertical edges pass
# through the B_i: each wire is attached at mid-height on an edge of the plate.
/**:
  ros__parameters:
    frame_id: world
    anchors: [
       0.0,         2.0,   1.5,
       1.73205081, -1.0,   1.5,
      -1.73205081, -1.0,   1.5,
      -1.73205081,  1.0,  -1.5,
       1.73205081,  1.0,  -1.5,
       0.0,        -2.0,  -1.5]
    attachments: [
      -0.25980762,  0.15, 0.0,
       0.25980762,  0.15, 0.0,
       0.0,        -0.30, 0.0,
      -0.25980762, -0.15, 0.0,
       0.0,         0.30, 0.0,
       0.25980762, -0.15, 0.0]
    wire_names: ["1", "2", "3", "4", "5", "6"]
    min_wire_length: 1.0
    max_wire_length: 5.0
    wire_diameter: 0.0
    # Vertices: the hexagon counter-clockwise from B_2 (30 deg) at Z = +0.01 (0..5), then at
    # Z = -0.01 (6..11). Facets counter-clockwise seen from outside, each ended by -1.
    platform_vertices: [
       0.25980762,  0.15, 0.01,
       0.0,         0.30, 0.01,
      -0.25980762,  0.15, 0.01,
      -0.25980762, -0.15, 0.01,
       0.0,        -0.30, 0.01,
       0.25980762, -0.15, 0.01,
       0.25980762,  0.15, -0.01,
       0.0,         0.30, -0.01,
      -0.25980762,  0.15, -0.01,
      -0.25980762, -0.15, -0.01,
       0.0,        -0.30, -0.01,
       0.25980762, -0.15, -0.01]
    platform_facets: [
      0, 1, 2, 3, 4, 5, -1,
      11, 10, 9, 8, 7, 6, -1,
      6, 7, 1, 0, -1,
      7, 8, 2, 1, -1,
      8, 9, 3, 2, -1,
      9, 10, 4, 3, -1,
      10, 11, 5, 4, -1,
      11, 6, 0, 5, -1]
