"""
Wire against a polyhedral body (Merlet 2004, §4).

Validated polyhedra, the planar pieces that bound a wire's interference region T, the exact
per-pose test and margin, and the sections of T.
"""
