# CoGiRo, the suspended 8-wire robot of LIRMM and Tecnalia, as CASPR models it: anchors,
# attachments, mass, centre of mass and tension limits from CASPR's
# data/model_config/models/SCDM/spatial_manipulators/CoGiRo/ (CoGiRo_cables.xml and
# CoGiRo_bodies.xml; the geometry was measured by laser tracker). Metres, kilograms, newtons.
# Its positions span x in [-7, 7], y in [-5, 5], z in [0, 5]; the wires cross (each anchor's
# wire goes to the far side of the platform). The source gives no wire diameter and no
# length limits: the line model, and lengths from 0.1 to 20 (any pose of that box).
# Its stated capability is a payload of more than 300 kg anywhere in that box: add it to
# platform_mass (391.058) to see what remains.
/**:
  ros__parameters:
    frame_id: world
    anchors: [
      -7.1775, -5.4361, 5.3911,
      -7.4594, -5.1504, 5.3999,
      -7.3911,  5.1940, 5.3976,
      -7.1026,  5.4753, 5.4094,
       7.2398,  5.3759, 5.4093,
       7.5208,  5.0851, 5.4200,
       7.4461, -5.2539, 5.3874,
       7.1608, -5.5342, 5.3973]
    attachments: [
       0.5032, -0.4928,  0.0,
      -0.5097,  0.3508,  0.9976,
      -0.5032, -0.2700,  0.0,
       0.4960,  0.3561,  0.9996,
      -0.5032,  0.4928,  0.0,
       0.4998, -0.3404,  0.9991,
       0.5021,  0.2750, -0.0007,
      -0.5045, -0.3463,  0.9976]
    wire_names: ["1", "2", "3", "4", "5", "6", "7", "8"]
    min_wire_length: 0.1
    max_wire_length: 20.0
    wire_diameter: 0.0
    platform_mass: 91.058
    centre_of_mass: [-0.034, -0.013, 0.264]
    min_tension: 100.0
    max_tension: 5000.0
