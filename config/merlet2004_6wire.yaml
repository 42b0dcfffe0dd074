# The example robot of Merlet (2004), section 3.2, in metres: the paper's numbers / 100.
# Anchors A_i on the base (two triangles at Z = +1.5 and Z = -1.5), attachments B_i on a
# planar hexagon of radius 0.3 around C, wire lengths between 1.0 and 5.0.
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
