"""ament_python package definition for flight_stack.

Works two ways: ``colcon build`` on a ROS 2 Jazzy install (setup.cfg puts the
executables in ``lib/flight_stack`` so ``ros2 run`` finds them), and ``pip install``
into the project's venv (``make``), where ``tools/venv_ament.py`` adds the same
ament index layout under the venv prefix.
"""

from pathlib import Path

from setuptools import find_packages, setup

PACKAGE = "flight_stack"


def tree(src: str, dst_root: str):
    """data_files entries that install every file below ``src`` under ``dst_root``."""
    entries = {}
    for path in sorted(Path(src).rglob("*")):
        if path.is_file() and "__pycache__" not in path.parts:
            target = str(Path(dst_root) / path.parent)
            entries.setdefault(target, []).append(str(path))
    return list(entries.items())


# Executables, one per node or tool.  Names are the ``ros2 run flight_stack <name>`` names.
CONSOLE_SCRIPTS = [
    "simulator = flight_sim.nodes.simulator_node:main",
    "pitch_hold = flight_control.nodes.pitch_hold_node:main",
    "roll_autopilot = flight_control.nodes.roll_autopilot_node:main",
    "yaw_damper = flight_control.nodes.yaw_damper_node:main",
    "altitude_hold = flight_control.nodes.altitude_hold_node:main",
    "heading_hold = flight_control.nodes.heading_hold_node:main",
    "quad_controller = flight_control.nodes.quad_controller_node:main",
    "fly = flight_apps.fly.cli:main",
    "analysis = flight_sim.nodes.analysis_node:main",
    "replay = flight_sim.nodes.replay_node:main",
    "flight-analyze = flight_apps.analyze:main",
    "flight-demo = flight_apps.demo:main",
    "flight-campaign = flight_apps.campaign.cli:main",
]

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(
        include=[
            "flight_sim",
            "flight_sim.*",
            "flight_control",
            "flight_control.*",
            "flight_ros",
            "flight_ros.*",
            "flight_apps",
            "flight_apps.*",
        ]
    ),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
        *tree("config", "share/" + PACKAGE),
        *tree("bags", "share/" + PACKAGE),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="flight_stack developers",
    maintainer_email="dev@flight-stack.invalid",
    description="Fixed-wing and quadrotor simulation and autopilots as ROS 2 nodes",
    license="Apache-2.0",
    tests_require=["pytest"],
    entry_points={"console_scripts": CONSOLE_SCRIPTS},
)
