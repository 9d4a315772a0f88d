# SPDX-License-Identifier: MIT
"""launch/twin.launch.py: read as source (no wheel of ``launch`` exists for this venv), every
parameter it passes is one its node declares, every remap is of a topic of ``interface.TOPICS``
into the namespace, and setup.py installs it; where launch_ros is importable, it runs."""
from __future__ import annotations

import ast

import pytest

from sawtooth_twin.ros.interface import TOPICS
from sawtooth_twin.ros.parameters import PARAMETERS
from tests.support import ROOT

LAUNCH = ROOT / "launch" / "twin.launch.py"
ISSUE_ARGUMENTS = {"namespace", "params_file", "scene", "record", "rerun", "profile",
                   "use_sim_time"}
ROS_OWN = {"use_sim_time"}  # declared by rclpy on every node


def module_constant(tree: ast.Module, name: str):
    """The literal value of a module-level assignment (keys only for a dict with calls)."""
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", None) == name
                                                for t in node.targets):
            if isinstance(node.value, ast.Dict):
                return {ast.literal_eval(k): v for k, v in zip(node.value.keys,
                                                               node.value.values)}
            return ast.literal_eval(node.value)
    raise KeyError(name)


def launched_nodes(source: str) -> dict[str, dict]:
    """executable -> {"parameters": names passed in dicts, "remappings": [(from, to)]}."""
    tree = ast.parse(source)
    nodes = {}
    for call in ast.walk(tree):
        if not (isinstance(call, ast.Call) and getattr(call.func, "id", None) == "Node"):
            continue
        kw = {k.arg: k.value for k in call.keywords}
        params = set()
        for item in getattr(kw.get("parameters"), "elts", []):
            if isinstance(item, ast.Dict):
                params |= {ast.literal_eval(k) for k in item.keys}
        remap = kw.get("remappings")
        remaps = (module_constant(tree, remap.id) if isinstance(remap, ast.Name)
                  else ast.literal_eval(remap) if remap is not None else [])
        nodes[ast.literal_eval(kw["executable"])] = {"parameters": params, "remappings": remaps}
    return nodes


def declared_by_commander() -> set[str]:
    """The parameters shaker_commander declares (read from its source)."""
    tree = ast.parse((ROOT / "sawtooth_twin" / "ros" / "commander.py").read_text())
    return {ast.literal_eval(c.args[0]) for c in ast.walk(tree)
            if isinstance(c, ast.Call) and getattr(c.func, "attr", None) == "declare_parameter"}


def wrong_parameters(source: str) -> list[str]:
    declared = {"twin_node": set(PARAMETERS) | ROS_OWN,
                "shaker_commander": declared_by_commander() | ROS_OWN}
    nodes = launched_nodes(source)
    return [f"{exe}: {p}" for exe, n in nodes.items()
            for p in sorted(n["parameters"] - declared.get(exe, set()))]


def test_the_launch_file_declares_the_arguments_a_user_expects():
    tree = ast.parse(LAUNCH.read_text())
    arguments = set(module_constant(tree, "ARGUMENTS"))
    assert ISSUE_ARGUMENTS <= arguments
    used = {ast.literal_eval(s.slice) for s in ast.walk(tree)
            if isinstance(s, ast.Subscript) and getattr(s.value, "id", None) == "arg"}
    assert used <= arguments, f"arguments used but not declared: {used - arguments}"


def test_every_parameter_it_passes_is_declared_by_its_node():
    nodes = launched_nodes(LAUNCH.read_text())
    assert set(nodes) == {"twin_node", "shaker_commander"}
    assert wrong_parameters(LAUNCH.read_text()) == []


def test_the_parameter_check_finds_an_unknown_parameter():
    """The check can fail: a parameter the twin does not declare is reported."""
    source = LAUNCH.read_text().replace('"record": ParameterValue', '"recording": ParameterValue')
    assert wrong_parameters(source) == ["twin_node: recording"]


def test_every_remap_puts_a_topic_of_the_table_into_the_namespace():
    names = {t.name for t in TOPICS.values()}
    for exe, node in launched_nodes(LAUNCH.read_text()).items():
        assert node["remappings"], f"{exe} has no /clock remap"
        for src, dst in node["remappings"]:
            assert src in names and src.startswith("/"), f"{exe}: {src} is not a topic"
            assert dst == src.lstrip("/"), f"{exe}: {src} -> {dst} is not into the namespace"


def test_setup_installs_the_launch_folder():
    tree = ast.parse((ROOT / "setup.py").read_text())
    trees = {ast.literal_eval(c.args[0]) for c in ast.walk(tree)
             if isinstance(c, ast.Call) and getattr(c.func, "id", None) == "tree"}
    assert {"config", "launch"} <= trees


def test_the_launch_file_runs(tmp_path):
    """With launch_ros (a ROS 2 workspace): the rig runs 2 simulated seconds in a namespace,
    records, and the launch ends when the twin does."""
    pytest.importorskip("launch_ros", reason="launch and launch_ros have no wheel for this "
                        "venv (no Jazzy wheels of them on PyPI); it runs in a ROS 2 workspace "
                        "after colcon build and source install/setup.bash")
    from launch import LaunchService  # only where the skip above did not happen
    from launch.actions import IncludeLaunchDescription
    from launch.launch_description_sources import PythonLaunchDescriptionSource

    params = tmp_path / "params.yaml"
    params.write_text("/**:\n  ros__parameters:\n    duration: 2.0\n    real_time_factor: 0.0\n")
    record = tmp_path / "rig.mcap"
    service = LaunchService()
    service.include_launch_description(IncludeLaunchDescription(
        PythonLaunchDescriptionSource(str(LAUNCH)),
        launch_arguments={"namespace": "/rig9", "params_file": str(params),
                          "record": str(record)}.items()))
    assert service.run() == 0
    assert record.stat().st_size > 0
