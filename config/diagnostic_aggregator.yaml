# diagnostic_aggregator analyzers for the statuses of interference_monitor (docs/node.md).
# Run beside the monitor, e.g.
#   ros2 run diagnostic_aggregator aggregator_node --ros-args --params-file diagnostic_aggregator.yaml
# Every status the monitor publishes on /diagnostics falls into exactly one group below,
# whatever the node's name or namespace (test/test_aggregator_config.py checks it): the
# analyzers match the task part of '<node name>: <task>'. For one monitor among several,
# copy a group and match with startswith: ['<node name>: '] instead.
analyzers:
  ros__parameters:
    path: Robot
    wire_interference:
      type: diagnostic_aggregator/AnalyzerGroup
      path: Wire interference
      analyzers:
        summary:
          type: diagnostic_aggregator/GenericAnalyzer
          path: Summary
          contains: [': summary']
        pairs:
          type: diagnostic_aggregator/GenericAnalyzer
          path: Wire pairs
          contains: [': wires ']
        bodies:
          type: diagnostic_aggregator/GenericAnalyzer
          path: Wires against bodies
          contains: [' bodies']
        lengths:
          type: diagnostic_aggregator/GenericAnalyzer
          path: Wire lengths
          contains: [': wire lengths']
