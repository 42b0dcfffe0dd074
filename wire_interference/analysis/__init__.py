"""
The robot, its parameters, one pose evaluated whole, and the workspace sections.

The parameter contract shared by the node and the CLI, the figures of a pose (lengths,
distances, margins, states) and the section of Fig. 1 with its interference-free cells.
"""
