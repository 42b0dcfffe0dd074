"""
The node's command line before and while rcl reads it: every problem as one InputError.

rcl's YAML parser takes time quadratic in the length of a list (a million facet indices
take minutes), and it runs in ``rclpy.init`` before any validation of the node. A list
longer than any parameter accepts is refused here first, naming the parameter, by counting
its items in the text: one pass over the file and nothing written. A file that cannot be
read or is not YAML is refused here too, with the line; what rcl itself refuses in
``rclpy.init`` (an unknown ``--ros-args`` option, an override it cannot parse, YAML it does
not take) ``init_problem`` turns into the same one-line form.
"""

import contextlib
import os
import re
import tempfile

from wire_interference.analysis.parameters import GEOMETRY_PARAMETERS
from wire_interference.bodies.polyhedron import MAX_FACET_INDICES, MAX_VERTICES
from wire_interference.errors import InputError
from wire_interference.live.settings import MONITOR_PARAMETERS
import yaml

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
        except OSError as error:
            raise InputError('--params-file', f'cannot read {path}: {error.strerror}') \
                from None
        for name, count in list_lengths(text):
            if count > MAX_LIST_ITEMS:
                raise InputError(name, f'{count} values in {path}, more than the '
                                       f'{MAX_LIST_ITEMS} any parameter accepts')
        try:
            yaml.safe_load(text)
        except yaml.YAMLError as error:
            mark = getattr(error, 'problem_mark', None)
            where = f' (line {mark.line + 1})' if mark is not None else ''
            problem = getattr(error, 'problem', None) or str(error).splitlines()[0]
            raise InputError('--params-file', f'{path} is not valid YAML: {problem}{where}') \
                from None


def init_problem(error):
    """
    Return the InputError for an exception of ``rclpy.init``, or None for another kind.

    rcl's messages end in the C source locations of the check (``, at /.../arguments.c:415``),
    which say nothing to a user and are left out.
    """
    kind = type(error).__name__
    text = str(error)
    if kind == 'UnknownROSArgsError':
        unknown = re.findall(r"'([^']*)'", text) or [text]
        return InputError('--ros-args', f'unknown argument {" ".join(unknown)}')
    if kind != 'RCLError':
        return None
    text = re.sub(r', at /[^,]*', '', text).removeprefix('failed to initialize rcl: ')
    found = re.match(r"Couldn't parse (params file|parameter override rule): '([^']*)'\. "
                     r'Error: (.*)', text)
    if found is None:
        return InputError('--ros-args', text)
    what, argument, why = found.groups()
    return InputError(argument, f'rcl cannot parse this {what.split()[-1]}: {why}')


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


@contextlib.contextmanager
def held_stderr():
    """
    Hold back what is written to file descriptor 2 meanwhile; pass it on unless it raises.

    rcl logs its own line (``Failed to parse global arguments``) before ``rclpy.init`` raises;
    the node says the problem once, in its own line, and drops rcl's.
    """
    with tempfile.TemporaryFile() as held:
        saved = os.dup(2)
        os.dup2(held.fileno(), 2)
        try:
            yield
        except BaseException:
            os.dup2(saved, 2)
            raise
        else:
            os.dup2(saved, 2)
            held.seek(0)
            os.write(2, held.read())
        finally:
            os.close(saved)
