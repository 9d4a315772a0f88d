# SPDX-License-Identifier: MIT
"""The twin and a shaker commander as one rig: ``ros2 launch sawtooth_twin twin.launch.py``.

Arguments (``name:=value``): ``namespace`` (the rig's, e.g. ``/rig1``; default: none),
``params_file`` (the twin's parameters; default: the installed ``config/twin.yaml``), ``scene``,
``record`` (an MCAP file; empty: none), ``rerun`` (a rerun viewer's URL to stream to; empty:
none), ``profile`` (the commander's drive profile: a file or the name of one in
``config/commands``), ``commander`` (false: the twin alone) and ``use_sim_time`` (the
commander, and the twin's own rclpy clock, follow the rig's ``/clock``). Both nodes remap
``/clock`` into the namespace (``/rig1/clock``), so several rigs in one domain each keep their
own clock; in the root namespace the remap changes nothing. When the twin exits (its
``duration`` reached, or refused at start), the launch ends.
"""
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, Shutdown
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration, PathJoinSubstitution
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue
from launch_ros.substitutions import FindPackageShare

ARGUMENTS = {  # name: (default, description)
    "namespace": ("", "the rig's namespace, e.g. /rig1 (default: none)"),
    "params_file": (PathJoinSubstitution([FindPackageShare("sawtooth_twin"), "config",
                                          "twin.yaml"]),
                    "the twin's parameters file (default: the installed config/twin.yaml)"),
    "scene": ("standard", "scene file, or the name of one in config/scenes"),
    "record": ("", "MCAP file to record to; empty: no recording"),
    "rerun": ("", "rerun viewer to stream to live, e.g. rerun+http://127.0.0.1:9876/proxy; "
                  "empty: none"),
    "profile": ("step", "the commander's drive profile: a file or a name in config/commands"),
    "commander": ("true", "also start shaker_commander"),
    "use_sim_time": ("false", "the nodes' rclpy clocks follow the rig's /clock"),
}
CLOCK_REMAP = [("/clock", "clock")]  # per rig: relative, so it lands in the namespace


def generate_launch_description() -> LaunchDescription:
    """The rig: the arguments, twin_node and shaker_commander."""
    arg = {name: LaunchConfiguration(name) for name in ARGUMENTS}
    sim_time = ParameterValue(arg["use_sim_time"], value_type=bool)
    twin = Node(package="sawtooth_twin", executable="twin_node", name="sawtooth_twin",
                namespace=arg["namespace"], output="screen", remappings=CLOCK_REMAP,
                parameters=[arg["params_file"], {
                    "scene": ParameterValue(arg["scene"], value_type=str),
                    "record": ParameterValue(arg["record"], value_type=str),
                    "rerun": ParameterValue(arg["rerun"], value_type=str),
                    "use_sim_time": sim_time}],
                on_exit=Shutdown(reason="twin_node exited"))
    commander = Node(package="sawtooth_twin", executable="shaker_commander",
                     name="shaker_commander", namespace=arg["namespace"], output="screen",
                     remappings=CLOCK_REMAP, condition=IfCondition(arg["commander"]),
                     parameters=[{"profile": ParameterValue(arg["profile"], value_type=str),
                                  "use_sim_time": sim_time}])
    return LaunchDescription([
        *(DeclareLaunchArgument(name, default_value=default, description=text)
          for name, (default, text) in ARGUMENTS.items()),
        twin, commander])
