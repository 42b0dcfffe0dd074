# How much of CoGiRo's box (x in [-7, 7], y in [-5, 5], z in [0, 5]) remains where its wires
# hold the platform with a payload (wire-interference sweep, docs/cli.md): the certified
# workspace of the three limits (lengths, tensions, interference) at the horizontal
# orientation, from none to 500 kg on its 91 kg. Its stated capability is 300 kg anywhere
# in the box. 6 cases at a coarse resolution, some seconds each here.
#
#   wire-interference sweep --params-file config/cogiro.yaml \
#       --sweep config/cogiro_payload_sweep.yaml --out out/cogiro_sweep
sweep:
  analysis: workspace
  box: [-7.0, -5.0, 0.0, 7.0, 5.0, 5.0]
  resolution: 0.25
  orientations: [[0, 0, 0]]
  designs:
    payload_mass: [0, 100, 200, 300, 400, 500]
  measure: free
  axis: payload_mass
