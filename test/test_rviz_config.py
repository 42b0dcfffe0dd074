"""``config/wire_interference.rviz`` shows topics the node publishes, with QoS that match."""

from conftest import CONFIG
import pytest
from rclpy.qos import DurabilityPolicy, ReliabilityPolicy
from robots import PAPER_FILE
from ros_harness import Harness

from wire_interference.analysis.parameter_file import load_robot
import yaml

pytestmark = pytest.mark.ros

DURABILITY = {'Volatile': DurabilityPolicy.VOLATILE,
              'Transient Local': DurabilityPolicy.TRANSIENT_LOCAL}
RELIABILITY = {'Reliable': ReliabilityPolicy.RELIABLE,
               'Best Effort': ReliabilityPolicy.BEST_EFFORT}


@pytest.fixture(scope='module')
def config():
    return yaml.safe_load((CONFIG / 'wire_interference.rviz').read_text())


def test_the_fixed_frame_is_the_example_robots_frame(config):
    frame = config['Visualization Manager']['Global Options']['Fixed Frame']
    assert frame == load_robot(PAPER_FILE).frame_id


def test_every_display_topic_is_published_by_the_node_with_compatible_qos(config):
    displays = [d for d in config['Visualization Manager']['Displays'] if 'Topic' in d]
    topics = {d['Topic']['Value'] for d in displays}
    assert {'/wire_interference/markers', '/wire_interference/section_markers'} <= topics
    harness = Harness(PAPER_FILE)
    try:
        assert harness.spin_until(lambda: all(
            harness.probe.get_publishers_info_by_topic(t) for t in topics))
        for display in displays:
            topic = display['Topic']
            [info] = [i for i in harness.probe.get_publishers_info_by_topic(topic['Value'])
                      if i.node_name == harness.monitor.get_name()]
            assert info.topic_type == 'visualization_msgs/msg/MarkerArray', topic['Value']
            offered, requested = info.qos_profile, topic
            # A subscriber may ask for less than is offered, never for more.
            if DURABILITY[requested['Durability Policy']] == DurabilityPolicy.TRANSIENT_LOCAL:
                assert offered.durability == DurabilityPolicy.TRANSIENT_LOCAL, topic['Value']
            if RELIABILITY[requested['Reliability Policy']] == ReliabilityPolicy.RELIABLE:
                assert offered.reliability == ReliabilityPolicy.RELIABLE, topic['Value']
    finally:
        harness.close()
