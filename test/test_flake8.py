# Copyright 2026 wire_interference maintainers
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

import pathlib

import ament_flake8
from ament_flake8.main import main_with_errors
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
AMENT_CONFIG = pathlib.Path(ament_flake8.__file__).parent / 'configuration' / 'ament_flake8.ini'


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8(tmp_path):
    # ament's configuration in one process: flake8's worker processes are forked, and a
    # fork of a process that ran DDS threads (the node tests) can deadlock.
    config = tmp_path / 'flake8.ini'
    config.write_text(AMENT_CONFIG.read_text() + 'jobs = 1\n')
    rc, errors = main_with_errors(argv=['--config', str(config)] + [str(ROOT / name) for name in (
        'wire_interference', 'test', 'bench', 'launch', 'setup.py')])
    assert rc == 0, f'Found {len(errors)} code style errors / warnings:\n' + '\n'.join(errors)
