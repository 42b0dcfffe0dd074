"""Robots written as ROS 2 parameter files, for the node started by the tests and the bench."""

import yaml


def write_parameter_file(path, robot, **parameters):
    """Write ``robot`` (and further parameters) as a ROS 2 parameter file for every node."""
    values = {
        'frame_id': robot.frame_id, 'wire_names': list(robot.wire_names),
        'anchors': robot.anchors.ravel().tolist(),
        'attachments': robot.attachments.ravel().tolist(),
        'min_wire_length': robot.min_lengths.tolist(),
        'max_wire_length': robot.max_lengths.tolist(),
        'wire_diameter': robot.wire_diameter}
    if robot.platform is not None:
        values['platform_vertices'] = robot.platform.vertices.ravel().tolist()
        values['platform_facets'] = [v for facet in robot.platform.facets for v in (*facet, -1)]
    values.update(parameters)
    path.write_text(yaml.safe_dump({'/**': {'ros__parameters': values}}))
    return path
