# A design sweep of the paper's robot (wire-interference sweep, docs/cli.md): how the
# certified interference-free volume at theta = 30 deg changes with the size of the base
# (the anchors scaled about their centre) and with the turn psi of the platform, at that
# orientation (spread 0) and for every orientation within +-1 deg of it (a set: its total
# workspace). 2 x 3 x 5 = 30 cases, wires only; each takes a second or a few here.
#
#   wire-interference sweep --params-file config/merlet2004_6wire.yaml \
#       --sweep config/merlet2004_sweep.yaml --out out/sweep
sweep:
  analysis: workspace
  bodies: false
  resolution: 0.2
  orientations:
    psi: [0, 40, 80]
    theta: [30]
    phi: [0]
  sets:
    spread: [[0, 0, 0], [1, 1, 1]]
  designs:
    anchor_scale: [0.8, 0.9, 1.0, 1.1, 1.2]
  measure: free
  axis: anchor_scale
