"""
A look at the node's parameter files before rcl parses them: refuse lists too long to use.

rcl's YAML parser takes time quadratic in the length of a list (a million facet indices
take minutes), and it runs in ``rclpy.init`` before any validation of the node. A list
longer than any parameter accepts is refused here first, naming the parameter, by counting
its items in the text: one pass over the file, no YAML parsing and nothing written.
"""

from wire_interference.analysis.parameters import GEOMETRY_PARAMETERS
from wire_interference.bodies.polyhedron import MAX_FACET_INDICES, MAX_VERTICES
from wire_interference.errors import InputError
from wire_interference.live.settings import MONITOR_PARAMETERS

#: The longest list any parameter accepts (obstacle meshes included).
MAX_LIST_ITEMS = max([3 * MAX_VERTICES, MAX_FACET_INDICES] + [
    spec.max_items for spec in GEOMETRY_PARAMETERS + MONITOR_PARAMETERS if spec.max_items])


def params_files(arguments):
    """Return the paths given with ``--params-file`` in a ROS command line."""
    return [arguments[k + 1] for k, argument in enumerate(arguments[:-1])
            if argument == '--params-file']


def check_params_files(arguments):
    """Raise InputError for the first list in a params file that is longer than accepted."""
    for path in params_files(arguments):
        try:
            with open(path, encoding='utf-8', errors='replace') as stream:
                text = stream.read()
        except OSError:
            continue  # rcl reports a file it cannot read
        for name, count in list_lengths(text):
            if count > MAX_LIST_ITEMS:
                raise InputError(name, f'{count} values in {path}, more than the '
                                       f'{MAX_LIST_ITEMS} any parameter accepts')


def list_lengths(text):
    """Yield (parameter name, number of items) for each list of a ROS 2 parameter file."""
    keys = []  # (indent, key) of the mapping the current line is in
    lines = text.split('\n')
    k = 0
    while k < len(lines):
        stripped = lines[k].strip()
        indent = len(lines[k]) - len(lines[k].lstrip())
        if stripped.startswith('- '):
            start = k
            while k < len(lines) and lines[k].strip().startswith('- '):
                k += 1
            yield _name(keys), k - start
            continue
        key, colon, rest = stripped.partition(':')
        if colon and not stripped.startswith('#'):
            while keys and keys[-1][0] >= indent:
                keys.pop()
            keys.append((indent, key.strip().strip('"\'')))
            rest = rest.strip()
            if rest.startswith('['):
                chunk = [rest]
                while ']' not in chunk[-1] and k + 1 < len(lines):
                    k += 1
                    chunk.append(lines[k])
                items = ''.join(chunk)[1:].split(']', 1)[0]
                yield _name(keys), items.count(',') + 1 if items.strip() else 0
        k += 1


def _name(keys):
    """Return the parameter name of a key path: the keys below ``ros__parameters``."""
    names = [key for _, key in keys]
    if 'ros__parameters' in names:
        names = names[names.index('ros__parameters') + 1:]
    return '.'.join(names)
