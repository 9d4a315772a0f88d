# SPDX-License-Identifier: MIT
"""config/twin.rviz and config/foxglove/twin.json: every topic they name is a topic of
``interface.TOPICS`` (in the root namespace), every RViz display subscribes with a QoS that the
twin's publisher can serve, and the Foxglove drift plot reads a stamped message on its header
time (simulated time)."""
from __future__ import annotations

import json

import yaml
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from sawtooth_twin.ros.interface import FIXED_FRAME_ID, TOPICS
from tests.support import ROOT

RVIZ = ROOT / "config" / "twin.rviz"
FOXGLOVE = ROOT / "config" / "foxglove" / "twin.json"
BY_NAME = {"/" + t.name.lstrip("/"): t for t in TOPICS.values()}  # as seen in the root ns
RELIABILITY = {"Reliable": ReliabilityPolicy.RELIABLE, "Best Effort": ReliabilityPolicy.BEST_EFFORT}
DURABILITY = {"Volatile": DurabilityPolicy.VOLATILE,
              "Transient Local": DurabilityPolicy.TRANSIENT_LOCAL}


def rviz_displays(config: dict) -> list[dict]:
    return config["Visualization Manager"]["Displays"]


def qos_problem(sub: dict, pub: QoSProfile) -> str | None:
    """Why a subscription with RViz's ``Topic`` settings gets nothing from ``pub`` (DDS's
    request-offered rules: reliable needs a reliable writer, transient local a transient
    local one), or None."""
    if RELIABILITY[sub["Reliability Policy"]] == ReliabilityPolicy.RELIABLE \
            and pub.reliability != ReliabilityPolicy.RELIABLE:
        return "asks reliable of a best-effort publisher"
    if DURABILITY[sub["Durability Policy"]] == DurabilityPolicy.TRANSIENT_LOCAL \
            and pub.durability != DurabilityPolicy.TRANSIENT_LOCAL:
        return "asks transient local of a volatile publisher"
    return None


def rviz_problems(config: dict) -> list[str]:
    out = []
    for d in rviz_displays(config):
        if "Topic" not in d:
            continue
        topic = d["Topic"]["Value"]
        if topic not in BY_NAME:
            out.append(f"{d['Name']}: {topic} is not a topic of the twin")
            continue
        problem = qos_problem(d["Topic"], BY_NAME[topic].qos)
        if problem:
            out.append(f"{d['Name']}: {topic} {problem}")
        if BY_NAME[topic].type.__name__ != d["Class"].split("/")[-1]:
            out.append(f"{d['Name']}: a {d['Class']} display of a {BY_NAME[topic].type_name}")
    return out


def test_rviz_shows_the_twins_topics_with_compatible_qos():
    config = yaml.safe_load(RVIZ.read_text())
    assert config["Visualization Manager"]["Global Options"]["Fixed Frame"] == FIXED_FRAME_ID
    shown = {d["Topic"]["Value"] for d in rviz_displays(config) if "Topic" in d}
    assert {"/particles/cloud", "/particles", "/channel/markers"} <= shown
    assert rviz_problems(config) == []


def test_the_rviz_check_finds_a_wrong_qos_and_an_unknown_topic():
    """The check can fail: the markers asked for as volatile work (a late viewer would miss
    them, but that is allowed), the cloud asked for as reliable does not, nor a topic the twin
    does not publish."""
    config = yaml.safe_load(RVIZ.read_text())
    for d in rviz_displays(config):
        if d.get("Topic", {}).get("Value") == "/particles/cloud":
            d["Topic"]["Reliability Policy"] = "Reliable"
        if d.get("Topic", {}).get("Value") == "/particles":
            d["Topic"]["Value"] = "/poses"
    assert rviz_problems(config) == [
        "Spheres (particles/cloud): /particles/cloud asks reliable of a best-effort publisher",
        "Spins (particles): /poses is not a topic of the twin"]


def foxglove_topics(layout: dict) -> dict[str, list[tuple[str, str]]]:
    """Topic -> [(panel id, field path or '')] of every topic the layout names."""
    out: dict[str, list[tuple[str, str]]] = {}
    for panel, config in layout["configById"].items():
        for topic in config.get("topics", {}):
            out.setdefault(topic, []).append((panel, ""))
        for path in config.get("paths", []):
            topic, _, field = path["value"].partition(".")
            out.setdefault(topic, []).append((panel, field))
        if "topicToRender" in config:
            out.setdefault(config["topicToRender"], []).append((panel, ""))
    return out


def has_field(msg_type: type, path: str) -> bool:
    """``twist.linear.y`` exists in ``msg_type`` (an rclpy message class)."""
    obj = msg_type()
    for part in path.split(".") if path else []:
        if part not in obj.get_fields_and_field_types():
            return False
        obj = getattr(obj, part)
    return True


def test_foxglove_names_only_the_twins_topics_and_fields():
    layout = json.loads(FOXGLOVE.read_text())
    topics = foxglove_topics(layout)
    unknown = [t for t in topics if t not in BY_NAME]
    assert not unknown, f"not topics of the twin: {unknown}"
    missing = [f"{panel}: {t}.{field}" for t, uses in topics.items() for panel, field in uses
               if not has_field(BY_NAME[t].type, field)]
    assert not missing, f"fields the messages do not have: {missing}"
    assert {"/particles/cloud", "/channel/markers", "/diagnostics",
            "/drift_speed/stamped"} <= set(topics)
    assert layout["configById"]["3D!twin"]["followTf"] == FIXED_FRAME_ID


def test_the_drift_plot_is_on_simulated_time():
    """Plotted by its header stamp, which the twin sets to simulated time: the topic must be
    a stamped one (a header in the frame of the table)."""
    layout = json.loads(FOXGLOVE.read_text())
    for path in layout["configById"]["Plot!drift"]["paths"]:
        topic = path["value"].partition(".")[0]
        assert path["timestampMethod"] == "headerStamp"
        fields = BY_NAME[topic].type.get_fields_and_field_types()
        assert BY_NAME[topic].framed and "header" in fields


def test_the_foxglove_check_finds_an_unknown_field():
    assert not has_field(BY_NAME["/drift_speed/stamped"].type, "twist.linear.w")
    assert has_field(BY_NAME["/drift_speed/stamped"].type, "twist.linear.y")
