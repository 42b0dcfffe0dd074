"""``make demo``'s live part: the pose source jumps across a line, the monitor sees it cross."""

import subprocess
import sys

from conftest import PROCESS_TIMEOUT
from node_process import NodeProcess
import pytest
from robots import PAPER_FILE

pytestmark = pytest.mark.ros


def test_the_demo_pose_source_shows_the_monitor_latching_a_crossing(tmp_path):
    node = NodeProcess(PAPER_FILE, folder=tmp_path)
    try:
        result = subprocess.run(
            [sys.executable, '-m', 'wire_interference.ros.pose_source', '--params-file',
             str(PAPER_FILE)], capture_output=True, text=True, timeout=PROCESS_TIMEOUT)
        assert result.returncode == 0, result.stderr + node.report()
        assert 'wires 3-4: ERROR crossed (latched until ~/reset)' in result.stdout
        assert 'cleared 1 latched crossing(s)' in result.stdout
    finally:
        node.stop()
