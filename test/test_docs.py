"""
The documents say what the code does: the tables and the limits they quote, read back.

Where the README or a page under docs/ quotes a parameter's type and default, a topic's type
and QoS, or a limit, the text is compared with the code it describes. And the README stays a
first read: at most 250 lines, wrapped at 100 like the code.
"""

import pathlib
import re

import pytest

from wire_interference.analysis.parameters import GEOMETRY_PARAMETERS, obstacle_parameters
from wire_interference.analysis.path_check import MAX_PIECES
from wire_interference.analysis.robot import MAX_WIRES
from wire_interference.bodies.polyhedron import MAX_FACET_INDICES, MAX_FACETS, MAX_VERTICES
from wire_interference.geometry.tolerances import MAX_REACH, QUATERNION_NORM_TOLERANCE
from wire_interference.live.log_throttle import LOG_PERIOD, MAX_CAUSES, MAX_MESSAGE_LENGTH
from wire_interference.live.settings import MAX_SECTION_HEIGHTS, MONITOR_PARAMETERS

ROOT = pathlib.Path(__file__).resolve().parents[1]
README = ROOT / 'README.md'
DOCS = sorted((ROOT / 'docs').glob('*.md'))
#: How the tables write a parameter's kind.
KIND_TEXT = {'bool': 'bool', 'double': 'double', 'double_array': 'double[]',
             'string': 'string', 'string_array': 'string[]', 'integer_array': 'integer[]'}


def section(path, heading):
    """Return the text of a document's section under ``heading`` (to the next heading)."""
    text = path.read_text()
    start = text.index(f'\n{heading}\n')
    following = re.search(r'\n#{1,3} ', text[start + len(heading) + 2:])
    end = len(text) if following is None else start + len(heading) + 2 + following.start()
    return text[start:end]


def table_rows(text):
    """Return the cells of every row of the tables in ``text`` (header and rule left out)."""
    rows = []
    for line in text.split('\n'):
        if not line.startswith('|') or set(line) <= set('|- '):
            continue
        rows.append([cell.strip() for cell in line.strip('|').split(' | ')])
    return [row for row in rows[1:] if row] if rows else []


def test_the_readme_stays_a_first_read_wrapped_at_100():
    lines = README.read_text().split('\n')
    assert len(lines) <= 250
    assert not [k + 1 for k, line in enumerate(lines) if len(line) > 100]


@pytest.mark.parametrize('document', DOCS, ids=[d.name for d in DOCS])
def test_the_prose_of_the_documents_wraps_at_100(document):
    """Tables and quoted program output (indented blocks) may run longer."""
    long = [k + 1 for k, line in enumerate(document.read_text().split('\n'))
            if len(line) > 100 and not line.startswith(('|', '    '))]
    assert not long, long


def default_text(spec):
    """Return how the monitor's table writes a default: numbers, empty, `text`, true/false."""
    value = spec.default
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, list):
        return 'empty' if not value else str(value)
    if isinstance(value, str):
        return f'`{value}`'
    return value


def test_the_monitor_parameter_table_is_the_parameter_contract():
    rows = table_rows(section(ROOT / 'docs' / 'node.md', '## Monitor parameters'))
    documented = {}
    for name, kind_and_default, _ in rows:
        parts = [part.strip() for part in kind_and_default.split(',')]
        documented[name.strip('`')] = parts
    assert list(documented) == [spec.name for spec in MONITOR_PARAMETERS]
    for spec in MONITOR_PARAMETERS:
        kind, default, *flags = documented[spec.name]
        assert kind == KIND_TEXT[spec.kind], spec.name
        expected = default_text(spec)
        if isinstance(expected, float):
            assert float(default.removesuffix(' s')) == expected, spec.name
        else:
            assert default == expected, spec.name
        assert ('read-only' in flags) == spec.read_only, spec.name


def test_the_robot_description_table_is_the_geometry_contract():
    rows = table_rows((ROOT / 'docs' / 'robot-description.md').read_text())
    documented = {}
    for names, kind, _ in rows:
        names = re.findall(r'`([^`]+)`', names)
        # Two names with a kind each ('double[3m], integer[]'), or one kind for both.
        kinds = kind.split(', ')
        if len(names) == 1 or len(kinds) != len(names) or any(k.startswith('or ') for k in kinds):
            kinds = [kind] * len(names)
        documented.update(zip(names, kinds))
    specs = list(GEOMETRY_PARAMETERS) + list(obstacle_parameters('<name>'))
    assert set(documented) == {spec.name for spec in specs}
    for spec in specs:
        kinds = documented[spec.name]
        if spec.kind == 'double_or_double_array':
            assert kinds.startswith('double, or double['), spec.name
        elif spec.kind.endswith('_array'):  # double[3n], string[n], integer[]
            assert kinds.startswith(KIND_TEXT[spec.kind][:-1]), spec.name
        else:
            assert re.match(rf'{KIND_TEXT[spec.kind]}\b(?!\[)', kinds), spec.name
        if spec.default not in (None, []):
            shown = f'`{spec.default}`' if isinstance(spec.default, str) else f'{spec.default:g}'
            assert f'default {shown}' in kinds, spec.name


#: Limits the documents quote, as they must read: (document, text).
QUOTED = [
    ('docs/node.md', f'at most {MAX_WIRES} wires'),
    ('docs/node.md', f'meshes of at most {MAX_FACETS} facets, {MAX_VERTICES} vertices and '
                     f'{MAX_FACET_INDICES} facet indices'),
    ('docs/node.md', f'{MAX_SECTION_HEIGHTS} section heights'),
    ('docs/node.md', f"farther than {MAX_REACH:g} × (the longest wire + the robot's size)"),
    ('docs/node.md', f'more than {QUATERNION_NORM_TOLERANCE:g} from 1'),
    ('docs/node.md', f'reaches {MAX_PIECES:,} pieces'.replace(',', ' ')),
    ('docs/robot-description.md', f'more than {MAX_FACETS} facets'),
    ('docs/failures-and-security.md', f'at most once every {LOG_PERIOD:g} s'),
    ('docs/failures-and-security.md', f'at most {MAX_CAUSES} causes'),
    ('docs/failures-and-security.md', f'cut at {MAX_MESSAGE_LENGTH} characters'),
]


@pytest.mark.parametrize('document, text', QUOTED)
def test_the_limits_the_documents_quote_are_the_codes(document, text):
    assert text in ' '.join((ROOT / document).read_text().split()), text


def interface_rows():
    """Return (name, kind, type, QoS cell) of the README's interface table."""
    rows = []
    for first, message_type, qos in table_rows(section(
            README, '## The live monitor: `interference_monitor`')):
        name = re.search(r'`([^`]+)`', first).group(1)
        kind = ('subscription' if '(in)' in first else 'service' if '(service)' in first
                else 'publisher')
        rows.append((name, kind, message_type, qos))
    return rows


def full_name(name):
    """Return a table's topic or service name as the graph has it."""
    return '/wire_interference/' + name[2:] if name.startswith('~/') else '/' + name.lstrip('/')


#: The services rclpy gives every node.
RCLPY_SERVICES = ('describe_parameters', 'get_parameter_types', 'get_parameters',
                  'get_type_description', 'list_parameters', 'set_parameters',
                  'set_parameters_atomically')


def type_name(interface_type):
    """Return a message or service type as the tables write it: ``package/Name``."""
    return f'{interface_type.__module__.split(".")[0]}/{interface_type.__name__}'


@pytest.mark.ros
def test_the_interface_table_is_what_the_node_offers(ros):
    """Every topic and service with its type and QoS, and nothing the table leaves out."""
    from rclpy.qos import DurabilityPolicy, ReliabilityPolicy
    node = ros.monitor
    offered = {'publisher': {p.topic_name: p for p in node.publishers},
               'subscription': {s.topic_name: s for s in node.subscriptions},
               'service': {s.service_name: s for s in node.services}}
    rows = interface_rows()
    for name, kind, message_type, qos in rows:
        endpoint = offered[kind].get(full_name(name))
        assert endpoint is not None, (name, kind)
        if kind == 'service':
            assert type_name(endpoint.srv_type) == message_type, name
            continue
        assert type_name(endpoint.msg_type) == message_type, name
        profile = endpoint.qos_profile
        reliability = ('BEST_EFFORT' if profile.reliability == ReliabilityPolicy.BEST_EFFORT
                       else 'RELIABLE')
        durability = ('TRANSIENT_LOCAL' if profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
                      else 'VOLATILE')
        written = qos.split(';')[0].split(' (')[0]
        assert written.split(', ')[0] == (reliability if durability == 'VOLATILE'
                                          else durability), name
        assert durability == 'VOLATILE' or reliability == 'RELIABLE', name
        assert profile.depth == int(re.search(r'depth (\d+)', written).group(1)), name
        assert ('deadline' in written) == (profile.deadline.nanoseconds > 0), name
    # Nothing of the node's own is left out; rclpy's parameter and type services, its
    # parameter events and /rosout are rclpy's.
    builtin = {f'/{node.get_name()}/{service}' for service in RCLPY_SERVICES}
    own = {(name, kind) for kind, endpoints in offered.items() for name in endpoints
           if name not in builtin | {'/rosout', '/parameter_events'}}
    assert own == {(full_name(name), kind) for name, kind, _, _ in rows}


def test_the_architecture_names_every_module_of_the_package_once():
    """docs/architecture.md's module table against the tree: none missing, none extra."""
    text = (ROOT / 'docs' / 'architecture.md').read_text()
    rows = table_rows(text.split('\n## ', 1)[0])
    named = []
    for row in rows:
        room = ''
        for name in re.findall(r'`([^`]+\.py)`', row[0]):
            if '/' in name:
                room, name = name.split('/')
            named.append(f'{room}/{name}' if room else name)
    package = ROOT / 'wire_interference'
    modules = sorted(str(path.relative_to(package)) for path in package.rglob('*.py')
                     if path.name != '__init__.py')
    assert sorted(named) == modules
