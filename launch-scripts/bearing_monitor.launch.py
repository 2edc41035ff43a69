"""ROS 2 Jazzy launch file: bearing_sim and bearing_monitor with the project's parameter files.

    ros2 launch launch-scripts/bearing_monitor.launch.py namespace:=/line1/pump3

The executables are the cargo binaries (target/release/bearing_sim, bearing_monitor); set
BEARING_BIN_DIR to another folder if they are installed elsewhere. Both run with
BEARING_NO_NETNS=1: on a Jazzy machine DDS uses the machine's network, as every ROS 2
node does (without it the nodes refuse to start outside launch-scripts/netns-run.sh).
"""

import os

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.actions import ExecuteProcess
from launch.substitutions import LaunchConfiguration

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN_DIR = os.environ.get("BEARING_BIN_DIR", os.path.join(ROOT, "target", "release"))
SIM_PARAMS = os.path.join(ROOT, "params", "sim.yaml")
MONITOR_PARAMS = os.path.join(ROOT, "params", "monitor.yaml")
# the nodes' opt-out of the private-namespace check (src/ros/node.rs NO_NETNS_ENV)
REAL_NETWORK = {"BEARING_NO_NETNS": "1"}


def generate_launch_description():
    namespace = LaunchConfiguration("namespace")
    return LaunchDescription(
        [
            DeclareLaunchArgument("namespace", default_value="/line1/pump3"),
            ExecuteProcess(
                cmd=[
                    os.path.join(BIN_DIR, "bearing_sim"),
                    "--ros-args",
                    "--params-file",
                    SIM_PARAMS,
                    "-r",
                    ["__ns:=", namespace],
                ],
                additional_env=REAL_NETWORK,
                output="screen",
            ),
            ExecuteProcess(
                cmd=[
                    os.path.join(BIN_DIR, "bearing_monitor"),
                    "--ros-args",
                    "--params-file",
                    MONITOR_PARAMS,
                    "-r",
                    ["__ns:=", namespace],
                ],
                additional_env=REAL_NETWORK,
                output="screen",
            ),
        ]
    )
