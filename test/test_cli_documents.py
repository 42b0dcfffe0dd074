"""
The CLI's JSON documents on the paper's robot, byte for byte as before the layout changed.

The files in ``fixtures/`` were written by ``wire-interference`` at commit 7ce13b8, before the
package was split into rooms (issue 11), with the commands of ``DOCUMENTS``; a change of
layout must not change a single byte of them.
"""

import json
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


def document(capsys, argv):
    """Return the JSON text the CLI writes for ``argv``."""
    extra = ['--json', '-'] if argv[0] == 'section' else ['--json']
    main(argv + extra)
    return capsys.readouterr().out


@pytest.mark.parametrize('name', sorted(DOCUMENTS))
def test_documents_are_byte_identical_to_those_before_the_move(capsys, name):
    expected = (FIXTURES / name).read_text()
    assert document(capsys, DOCUMENTS[name]) == expected
    assert json.loads(expected), 'a real document'
