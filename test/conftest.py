"""Shared test settings: hypothesis profiles, the config directory, DDS isolation."""

import os
import pathlib

from hypothesis import HealthCheck, Phase, settings
import numpy
import pytest

CONFIG = pathlib.Path(__file__).resolve().parents[1] / 'config'

# DDS stays on loopback, and each test run takes a domain of its own so that two runs on one
# machine never see each other (../shared/ros-jazzy-from-pip.md). Subprocesses inherit both.
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
_RUN = os.getpid() % 50
ROS_DOMAIN_ID = 1 + _RUN
os.environ['ROS_DOMAIN_ID'] = str(ROS_DOMAIN_ID)
#: Domains of their own (51-200, three per run) for the nodes that tests kill or freeze: a
#: node stopped in the middle of a write into Fast DDS's shared-memory ports can leave them
#: damaged, and the test process crashed (SIGSEGV) tearing down a participant after one.
SPARE_DOMAINS = dict(zip(('heartbeat SIGKILL', 'heartbeat SIGSTOP', 'drawing SIGKILL'),
                         range(51 + 3 * _RUN, 54 + 3 * _RUN)))

#: Seconds a test gives a process it starts (a node, the CLI) to finish or to be ready: a
#: hang guard, not a speed bound. A first start compiles the kernels, 10-30 s on an idle
#: machine and several times that on a loaded one.
PROCESS_TIMEOUT = 600.0

# No explain phase: it re-runs a failing example under sys.settrace, which for the tests that
# loop over hundreds of poses takes many minutes and gigabytes before the failure is shown.
PHASES = [Phase.explicit, Phase.reuse, Phase.generate, Phase.target, Phase.shrink]
settings.register_profile(
    'default', deadline=None, max_examples=60, phases=PHASES,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
settings.register_profile(
    'quick', deadline=None, max_examples=10, phases=PHASES,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
settings.register_profile(
    'thorough', deadline=None, max_examples=1000, phases=PHASES,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
settings.register_profile(
    'debug', deadline=None, max_examples=300, phases=[Phase.explicit, Phase.reuse, Phase.generate])
settings.load_profile(os.environ.get('HYPOTHESIS_PROFILE', 'default'))

# Failing hypothesis examples print their arrays in full, so that they can be replayed.
numpy.set_printoptions(precision=17, floatmode='unique')


@pytest.fixture
def ros():
    """Yield the monitor node on the paper's robot and a probe in one executor (ros_harness)."""
    # Imported here, so that the tests of the pure core never load rclpy.
    from robots import PAPER_FILE
    from ros_harness import Harness
    harness = Harness(PAPER_FILE)
    yield harness
    harness.close()


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """Keep each phase's report on the test item, so that fixtures can see a failure."""
    outcome = yield
    report = outcome.get_result()
    setattr(item, f'report_{report.when}', report)


@pytest.fixture
def node_process(request, tmp_path):
    """
    Yield a function that starts the node as its own process (``node_process.NodeProcess``).

    It returns once the node says it is monitoring (``ready=False``: at once). Every node
    started is stopped at the end; when the test failed, the last lines of each
    node's log are printed with the failure.
    """
    from node_process import NodeProcess
    started = []

    def start(params_file, overrides=(), ready=True, **options):
        node = NodeProcess(params_file, overrides, tmp_path / f'node{len(started)}', **options)
        started.append(node)
        if ready:
            assert node.ready(), node.report()
        return node

    yield start
    report = getattr(request.node, 'report_call', None)
    for node in started:
        if report is not None and report.failed:
            print(node.report(stacks=node.alive()))
        node.stop()
