"""Start-up failures of the node: exit code 2 and one line naming what and why, never more."""

import subprocess
import sys

from conftest import PROCESS_TIMEOUT
import pytest
from robots import PAPER_FILE

pytestmark = pytest.mark.ros

RCL_REFUSES = "wire_interference:\n  ros__parameters:\n    anchors: [1.0, 'a']\n"
NOT_YAML = 'wire_interference:\n  ros__parameters:\n    anchors: [1.0, 2.0\n  bad: : :\n'


def start(tmp_path, *arguments, text=None):
    """Run the node with these ROS arguments; return (exit code, stderr lines)."""
    params = tmp_path / 'robot.yaml'
    params.write_text(PAPER_FILE.read_text() if text is None else text)
    arguments = [str(params) if a == 'PARAMS' else a for a in arguments]
    result = subprocess.run([sys.executable, '-m', 'wire_interference.ros.process', '--ros-args',
                             *arguments], capture_output=True, text=True, timeout=PROCESS_TIMEOUT)
    return result.returncode, [line for line in result.stderr.splitlines() if line.strip()]


@pytest.mark.parametrize('arguments, text, expected', [
    (['--params-file', 'MISSING.yaml'], None,
     '--params-file: cannot read MISSING.yaml: No such file or directory'),
    (['--params-file', 'PARAMS'], NOT_YAML, 'is not valid YAML: '),
    (['--params-file', 'PARAMS'], RCL_REFUSES, 'rcl cannot parse this file: '),
    (['--params-file', 'PARAMS', '--no-such-option'], None,
     '--ros-args: unknown argument --no-such-option'),
    (['--params-file', 'PARAMS', '-p', 'warning_distance'], None,
     '-p warning_distance: rcl cannot parse this rule'),
    (['--params-file', 'PARAMS', '-p', 'warning_distance:=near'], None,
     "warning_distance: expected a double, got the string 'near'"),
])
def test_a_bad_start_exits_2_with_one_line(tmp_path, arguments, text, expected):
    code, lines = start(tmp_path, *arguments, text=text)
    assert code == 2, lines
    assert len(lines) == 1, lines
    assert lines[0].startswith('interference_monitor: error: ') and expected in lines[0], lines
