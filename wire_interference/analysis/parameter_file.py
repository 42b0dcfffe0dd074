"""
A ROS 2 parameter file read as a node would get it, and the robot it describes.

The CLI and the Python API read the node's own parameter file; ``load_robot`` gives the
WireRobot that the node named ``node_name`` would monitor with it.
"""

from wire_interference.analysis.parameters import robot_from_parameters
from wire_interference.analysis.robot import WireRobot
from wire_interference.errors import InputError
import yaml

#: The node name whose sections a parameter file is read for, unless told otherwise.
DEFAULT_NODE_NAME = 'wire_interference'


def load_robot(path, node_name: str = DEFAULT_NODE_NAME) -> WireRobot:
    """
    Return the robot that the parameter file at ``path`` describes for node ``node_name``.

    Raises InputError naming the parameter and the problem, or ``--params-file`` for a file
    that cannot be read or has no section for the node.
    """
    return robot_from_parameters(load_parameter_file(path, node_name))


def load_parameter_file(path, node_name):
    """
    Return the parameters a node called ``node_name`` would get from a ROS 2 parameter file.

    Sections that apply, in increasing precedence: ``/**``, ``/**/<node>``, ``<node>`` and
    ``/<node>`` (``node_name`` may carry a namespace, ``/ns/node``). Nested mappings under
    ``ros__parameters`` become dotted names, as in ROS 2.
    """
    document = read_yaml(path, '--params-file')
    if not isinstance(document, dict):
        raise InputError('--params-file', f'{path} is not a mapping of node names')
    base = node_name.rsplit('/', 1)[-1]
    keys = ['/**', '**', f'/**/{base}', base, f'/{base}', node_name, '/' + node_name.lstrip('/')]
    merged = {}
    found = False
    for key in dict.fromkeys(keys):
        section = document.get(key)
        if section is None:
            continue
        if not isinstance(section, dict) or not isinstance(
                section.get('ros__parameters'), dict):
            raise InputError('--params-file', f'section {key!r} has no ros__parameters mapping')
        found = True
        merged.update(_flatten(section['ros__parameters']))
    if not found:
        raise InputError('--params-file', f'{path} has no section for node {node_name!r} '
                         f'(sections: {", ".join(map(str, document))})')
    return merged


def read_yaml(path, option):
    """Return the YAML document of a file; InputError naming ``option`` when it cannot."""
    try:
        with open(path, encoding='utf-8') as stream:
            return yaml.safe_load(stream)
    except OSError as error:
        raise InputError(option, f'cannot read {path}: {error.strerror}') from None
    except yaml.YAMLError as error:
        raise InputError(option, f'{path} is not valid YAML: {error}') from None


def _flatten(mapping, prefix=''):
    flat = {}
    for key, value in mapping.items():
        name = f'{prefix}{key}'
        if isinstance(value, dict):
            flat.update(_flatten(value, name + '.'))
        else:
            flat[name] = value
    return flat
