"""
The CLI's JSON documents on the paper's robot, as they were before the layout changed.

The files in ``fixtures/`` were written by ``wire-interference`` at commit 7ce13b8, before the
package was split into rooms (issue 11), with the commands of ``DOCUMENTS``. The move into
rooms changed no byte of them (checked then). The compiled kernels (issue 12) evaluate in
another order of floating-point operations, so since then the documents must have the same
keys, texts and flags, and numbers equal to within 1e-12 (relative and absolute), except for
what ``CHANGED`` lists and its test explains, and the keys ``ADDED`` and ``NEW_KEYS`` list.
"""

import json
import math
import pathlib

import pytest
from robots import PAPER_FILE

from wire_interference.cli.main import main

FIXTURES = pathlib.Path(__file__).resolve().parent / 'fixtures'
ROBOT = ['--params-file', str(PAPER_FILE)]
#: File name: the command that wrote it.
DOCUMENTS = {
    'section_fig1_wires.json': ['section', *ROBOT, '--no-bodies', '--z', '0', '--euler', '70',
                                '30', '0', '--point', '0', '0', '--point', '9', '9'],
    'section_fig1_plate.json': ['section', *ROBOT, '--z', '0', '--euler', '70', '30', '0'],
    'section_psi20_plate.json': ['section', *ROBOT, '--z', '0', '--euler', '20', '30', '0'],
    'section_eq2.json': ['section', *ROBOT, '--no-bodies', '--z', '1.5', '--quaternion', '0',
                         '0', '0', '1', '--extent', '-1', '1', '-2', '2'],
    'check_clear.json': ['check', *ROBOT, '--pose', '0', '0', '0', '--euler', '20', '30', '0',
                         '--warning-distance', '0.05'],
    'check_interfering.json': ['check', *ROBOT, '--pose', '0', '0', '0', '--euler', '70', '30',
                               '0'],
}


#: Parts of documents that the exact regions of issue 12 changed on purpose.
CHANGED = {'section_eq2.json': ('cells', 'fragments')}
#: Keys added since, per entry of a list: (list, key). Issue 14 says where each point lies.
ADDED = {'section_fig1_wires.json': ('located', 'where')}
#: Keys added since to every section: issue 36 lists the fragments apart from the cells.
NEW_KEYS = ('fragments',)


def document(capsys, argv):
    """Return the JSON text the CLI writes for ``argv``."""
    extra = ['--json', '-'] if argv[0] == 'section' else ['--json']
    main(argv + extra)
    return capsys.readouterr().out


def assert_same(actual, expected, where='document'):
    """Assert two JSON values equal, numbers to within 1e-12."""
    if isinstance(expected, dict):
        assert isinstance(actual, dict) and list(actual) == list(expected), where
        for key in expected:
            assert_same(actual[key], expected[key], f'{where}.{key}')
    elif isinstance(expected, list):
        assert isinstance(actual, list) and len(actual) == len(expected), where
        for k, (a, e) in enumerate(zip(actual, expected)):
            assert_same(a, e, f'{where}[{k}]')
    elif isinstance(expected, float) and not isinstance(expected, bool):
        assert isinstance(actual, float), where
        close = math.isclose(actual, expected, rel_tol=1e-12, abs_tol=1e-12)
        assert close, (where, actual, expected)
    else:
        assert type(actual) is type(expected) and actual == expected, (where, actual, expected)


@pytest.mark.parametrize('name', sorted(DOCUMENTS))
def test_documents_are_those_before_the_move(capsys, name):
    expected = json.loads((FIXTURES / name).read_text())
    actual = json.loads(document(capsys, DOCUMENTS[name]))
    assert expected, 'a real document'
    for key in CHANGED.get(name, ()):
        actual.pop(key), expected.pop(key, None)
    for key in NEW_KEYS if name.startswith('section') and name not in CHANGED else ():
        assert actual.pop(key) == [], "the paper's sections have no fragment"
    if name in ADDED:
        entries, key = ADDED[name]
        for entry in actual[entries]:
            assert isinstance(entry.pop(key), str)
    assert_same(actual, expected)


def test_an_exact_region_apex_splits_the_cell_that_rounding_joined(capsys):
    """
    Z = 1.5 has one cell more than before, the same free area: rounding joined two cells.

    At Z = 1.5 (the anchors' height) the pairs 1-2, 1-3 and 2-3 have their regions in the
    plane and pair 1-4 a line along a region's border. Before, the regions' apexes came off
    by 1e-16 (2.3000000000000003 for 2.3), the line stopped that short of the region, and
    two parts of the free area stayed one cell; now they are computed exactly (P's affine
    coordinates, issue 12), the line reaches the region, and the parts are two cells, which
    share that line: the same free area, one cell more.
    """
    from shapely.geometry import Polygon
    expected = json.loads((FIXTURES / 'section_eq2.json').read_text())['cells']
    written = json.loads(document(capsys, DOCUMENTS['section_eq2.json']))
    actual = written['cells'] + written['fragments']
    assert len(actual) == len(expected) + 1
    assert sum(c['area'] for c in actual) == pytest.approx(sum(c['area'] for c in expected),
                                                           rel=1e-9)
    parts = [Polygon(c['polygon'], c['holes']) for c in actual]
    shared = parts[0].intersection(parts[-1])
    assert shared.geom_type == 'LineString' and shared.length > 0.1
