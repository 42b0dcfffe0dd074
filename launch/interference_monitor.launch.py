"""Launch the interference monitor with a robot description (ROS 2 installs with launch)."""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description():
    default = os.path.join(get_package_share_directory('wire_interference'), 'config',
                           'merlet2004_6wire.yaml')
    return LaunchDescription([
        DeclareLaunchArgument('params_file', default_value=default,
                              description='ROS 2 parameter file describing the robot'),
        DeclareLaunchArgument('pose_topic', default_value='pose',
                              description='PoseStamped topic of the end-effector pose'),
        Node(package='wire_interference', executable='interference_monitor',
             name='wire_interference', output='screen',
             parameters=[LaunchConfiguration('params_file')],
             remappings=[('pose', LaunchConfiguration('pose_topic'))]),
    ])
