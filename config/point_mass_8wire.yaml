# A point-mass robot: eight wires from the corners of a 4 x 4 x 3 m frame meet at one point,
# the platform (a 3-DOF robot: every attachment is 0, so every pair shares B). An
# illustration, not a published robot. Its wires can touch only where B lies in line with
# two anchors beyond one of them: outside the frame, where the longest wires (6 m) still
# reach. Metres, kilograms, newtons.
/**:
  ros__parameters:
    frame_id: world
    anchors: [
      -2.0, -2.0, 0.0,
       2.0, -2.0, 0.0,
       2.0,  2.0, 0.0,
      -2.0,  2.0, 0.0,
      -2.0, -2.0, 3.0,
       2.0, -2.0, 3.0,
       2.0,  2.0, 3.0,
      -2.0,  2.0, 3.0]
    attachments: [
      0.0, 0.0, 0.0,
      0.0, 0.0, 0.0,
      0.0, 0.0, 0.0,
      0.0, 0.0, 0.0,
      0.0, 0.0, 0.0,
      0.0, 0.0, 0.0,
      0.0, 0.0, 0.0,
      0.0, 0.0, 0.0]
    min_wire_length: 0.1
    max_wire_length: 6.0
    wire_diameter: 0.0
    platform_mass: 5.0
    centre_of_mass: [0.0, 0.0, 0.0]
    min_tension: 10.0
    max_tension: 500.0
