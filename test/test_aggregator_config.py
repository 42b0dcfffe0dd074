"""
``config/diagnostic_aggregator.yaml`` puts every status of the monitor in exactly one group.

diagnostic_aggregator's GenericAnalyzer takes a status when its name starts with one of
``startswith`` or ``find_and_remove_prefix``, contains one of ``contains``, or equals one of
``name`` or ``expected`` (its documentation); those rules are implemented here, and a key
they do not cover (``regex``) fails the test rather than being guessed.
"""

from conftest import CONFIG
import pytest
from robots import CLEAR_POSE, paper_robot

from wire_interference.live.monitor import Monitor
from wire_interference.live.settings import MonitorSettings
import yaml

RULES = ('startswith', 'find_and_remove_prefix', 'contains', 'name', 'expected')
KNOWN = {'type', 'path', 'timeout', 'num_items', 'discard_stale', 'remove_prefix', *RULES}


def generic_analyzers(analyzers, path=''):
    """Yield (path, parameters) of every GenericAnalyzer, inside groups too."""
    for key, analyzer in analyzers.items():
        if not isinstance(analyzer, dict):
            continue
        if analyzer['type'] == 'diagnostic_aggregator/AnalyzerGroup':
            yield from generic_analyzers(analyzer['analyzers'], f'{path}/{analyzer["path"]}')
        else:
            assert analyzer['type'] == 'diagnostic_aggregator/GenericAnalyzer', key
            assert set(analyzer) <= KNOWN, set(analyzer) - KNOWN
            yield f'{path}/{analyzer["path"]}', analyzer


def values(analyzer, rule):
    value = analyzer.get(rule, [])
    return [value] if isinstance(value, str) else list(value)


def matches(analyzer, name):
    """Return whether a GenericAnalyzer takes a status of this name."""
    return (any(name.startswith(p) for p in values(analyzer, 'startswith')
                + values(analyzer, 'find_and_remove_prefix'))
            or any(part in name for part in values(analyzer, 'contains'))
            or name in values(analyzer, 'name') + values(analyzer, 'expected'))


def published_names(node_name):
    """Return the names of every status the monitor publishes for the paper's robot."""
    monitor = Monitor(paper_robot(), MonitorSettings(), node_name)
    monitor.pose('world', 10.0, 10.0, *CLEAR_POSE)
    return [status.name for status in monitor.statuses(10.0)]


@pytest.mark.parametrize('node_name', ['wire_interference', 'left_monitor',
                                       'right/wire_interference'])
def test_every_status_is_matched_by_exactly_one_analyzer(node_name):
    config = yaml.safe_load((CONFIG / 'diagnostic_aggregator.yaml').read_text())
    analyzers = list(generic_analyzers(config['analyzers']['ros__parameters']))
    names = published_names(node_name)
    assert len(names) == 15 + 6 + 2  # pairs, wires against the plate, lengths, summary
    for name in names:
        taken = [path for path, analyzer in analyzers if matches(analyzer, name)]
        assert len(taken) == 1, f'{name!r} is taken by {taken}'
    used = {path for path, analyzer in analyzers for name in names if matches(analyzer, name)}
    assert used == {path for path, _ in analyzers}, 'an analyzer that takes nothing'
