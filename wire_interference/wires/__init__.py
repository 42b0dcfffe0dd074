"""
Wire against wire at a fixed orientation (Merlet 2004, §2–3).

The interference plane P, the constraint and separating planes S1–S3, the interference
region, its sections Z = z (the interference lines) and the crossing between two poses.
"""
