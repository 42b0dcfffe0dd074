"""ament_python package wire_interference (see README.md)."""

import glob

from setuptools import find_packages, setup

PACKAGE = 'wire_interference'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', [f'resource/{PACKAGE}']),
        (f'share/{PACKAGE}', ['package.xml']),
        (f'share/{PACKAGE}/config',
         sorted(glob.glob('config/*.yaml') + glob.glob('config/*.csv')
                + glob.glob('config/*.rviz'))),
        (f'share/{PACKAGE}/launch', sorted(glob.glob('launch/*.py'))),
    ],
    install_requires=['setuptools'],
    extras_require={'test': ['pytest', 'hypothesis']},
    zip_safe=True,
    maintainer='wire_interference maintainers',
    maintainer_email='maintainers@wire-interference.example.org',
    description='Exact wire interference analysis and live monitoring for wire robots.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'wire-interference = wire_interference.cli.main:console',
            'interference_monitor = wire_interference.ros.process:main',
            'demo_pose_source = wire_interference.ros.pose_source:main',
        ],
    },
)
