# SPDX-License-Identifier: MIT
"""simulation_interfaces, built from vendor/simulation_interfaces into the venv by
tools/build_interfaces.py (make venv): the vendored files are upstream's (git blob ids of the
Jazzy release), every type hash of the build equals one computed independently by rosbags from
the definitions' text, and so does the hash the running type supports announce on a real graph;
the built messages, services' and action's parts serialize and deserialize, and rosbags reads
and writes the same bytes."""
from __future__ import annotations

import array
import hashlib
import importlib.util
import json
import re
import sys
import time
from pathlib import Path

import pytest
import rclpy
from rclpy.action import ActionServer
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.serialization import deserialize_message, serialize_message
from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.base import Nodetype
from simulation_interfaces.action import SimulateSteps
from simulation_interfaces.msg import Result, SimulationState, SimulatorFeatures
from simulation_interfaces.srv import (
    GetSimulationState,
    GetSimulatorFeatures,
    ResetSimulation,
    SetSimulationState,
    StepSimulation,
)
from type_description_interfaces.srv import GetTypeDescription
from unique_identifier_msgs.msg import UUID

from tests.support import ROOT

PKG = "simulation_interfaces"
VENDORED = ROOT / "vendor" / PKG
# `git ls-tree 1.5.1` of github.com/ros-simulation/simulation_interfaces (tag 1.5.1, commit
# a3c60ff, the Jazzy release): the blob id of every file vendored, so its text is upstream's
UPSTREAM_BLOBS = {
    "LICENSE": "261eeb9e9f8b2b4b0d119366dda99c6fd7d35c64",
    "action/SimulateSteps.action": "4ba9ab72acb0e52e09b04326e88f3d77aeebb808",
    "msg/Result.msg": "64f3879daecb0eaeeab3b363b8e8bb6c3cb987e3",
    "msg/SimulationState.msg": "24246f7aae53829e307652f4ce1fccb0c0ae8c42",
    "msg/SimulatorFeatures.msg": "1073dee5931dd85e353939187f80bcdb527886f2",
    "srv/GetSimulationState.srv": "9b4cd2cdbc52ac4bbd2e372ed838fa923b041830",
    "srv/GetSimulatorFeatures.srv": "785efa84e2762a9c612e17108b9b201743fa09c3",
    "srv/ResetSimulation.srv": "a53afd53dc65c42566227e7d7f7ce3cce61c10d7",
    "srv/SetSimulationState.srv": "e5a96044049b675d4e77972008883b95b98d7ba6",
    "srv/StepSimulation.srv": "6ec13766930f8accaee68db20391931379753d0f",
}
# The classes rosidl built, by interface name
BUILT = {"msg/Result": Result, "msg/SimulationState": SimulationState,
         "msg/SimulatorFeatures": SimulatorFeatures,
         "srv/GetSimulationState": GetSimulationState,
         "srv/GetSimulatorFeatures": GetSimulatorFeatures,
         "srv/ResetSimulation": ResetSimulation, "srv/SetSimulationState": SetSimulationState,
         "srv/StepSimulation": StepSimulation, "action/SimulateSteps": SimulateSteps}
# ServiceEventInfo's client_gid is `char[16]`, which rosidl reads as uint8[16]; rosbags 0.11.9
# hashes `char` as a type of its own (its hash of ServiceEventInfo is RIHS01_83f8...), so the
# reference uses the uint8 reading, checked below against the hash the Jazzy wheels carry
EVENT_INFO = ("uint8 event_type\nbuiltin_interfaces/Time stamp\nuint8[16] client_gid\n"
              "int64 sequence_number")


def blob_id(path: Path) -> str:
    """git's blob id of a file (sha1 of 'blob <size>\\0' and the bytes)."""
    data = path.read_bytes()
    return hashlib.sha1(b"blob %d\0" % len(data) + data).hexdigest()


def rename(node: tuple) -> tuple:
    """A rosbags field type with the names rosbags' msg parser gives a service's or an
    action's part (pkg/srv/msg/X) moved where rosidl has them (pkg/srv/X)."""
    kind, payload = node
    if kind == Nodetype.NAME:
        return kind, re.sub(r"^(\w+)/(srv|action)/msg/", r"\1/\2/", payload)
    if kind in (Nodetype.ARRAY, Nodetype.SEQUENCE):
        return kind, (rename(payload[0]), payload[1])
    return node


def parsed(text: str, name: str) -> dict:
    """rosbags' definition of the msg text ``text`` as type ``name`` (pkg/kind/Type): parsed
    as pkg/msg/Type, so that a relative name in it is a message of the package, as rosidl
    resolves it in a .srv or .action, then named ``name``."""
    pkg, _, typ = name.split("/")
    ((consts, fields),) = get_types_from_msg(text, f"{pkg}/msg/{typ}").values()
    return {name: (consts, [(f, rename(t)) for f, t in fields])}


def service(name: str, request: str, response: str) -> dict:
    """A service's types as rosidl's type description composes them: request, response, the
    event (service_msgs' info and at most one of each) and the service of the three."""
    return {**parsed(request, f"{name}_Request"), **parsed(response, f"{name}_Response"),
            **parsed(f"service_msgs/ServiceEventInfo info\n{name}_Request[<=1] request\n"
                     f"{name}_Response[<=1] response", f"{name}_Event"),
            **parsed(f"{name}_Request request_message\n{name}_Response response_message\n"
                     f"{name}_Event event_message", name)}


def action(name: str, goal: str, result: str, feedback: str) -> dict:
    """An action's types as rosidl composes them: goal, result and feedback, the send-goal
    and get-result services, the feedback message and the action of the six."""
    return {**parsed(goal, f"{name}_Goal"), **parsed(result, f"{name}_Result"),
            **parsed(feedback, f"{name}_Feedback"),
            **service(f"{name}_SendGoal", f"unique_identifier_msgs/UUID goal_id\n{name}_Goal goal",
                      "bool accepted\nbuiltin_interfaces/Time stamp"),
            **service(f"{name}_GetResult", "unique_identifier_msgs/UUID goal_id",
                      f"int8 status\n{name}_Result result"),
            **parsed(f"unique_identifier_msgs/UUID goal_id\n{name}_Feedback feedback",
                     f"{name}_FeedbackMessage"),
            **parsed(f"{name}_Goal goal\n{name}_Result result\n{name}_Feedback feedback\n"
                     f"{name}_SendGoal send_goal_service\n{name}_GetResult get_result_service\n"
                     f"{name}_FeedbackMessage feedback_message", name)}


def parts(path: Path) -> list[str]:
    """The msg texts of a .srv or .action file, between its '---' lines."""
    return re.split(r"^---$", path.read_text(), flags=re.MULTILINE)


def definitions(pkg: str, root: Path) -> dict:
    """rosbags' definitions of every msg, srv and action file under ``root``."""
    types = {}
    for path in sorted(root.glob("msg/*.msg")):
        types.update(parsed(path.read_text(), f"{pkg}/msg/{path.stem}"))
    for path in sorted(root.glob("srv/*.srv")):
        types.update(service(f"{pkg}/srv/{path.stem}", *parts(path)))
    for path in sorted(root.glob("action/*.action")):
        types.update(action(f"{pkg}/action/{path.stem}", *parts(path)))
    return types


def reference_store(*packages: tuple[str, Path]):
    """rosbags' Jazzy type store, ServiceEventInfo read as rosidl reads it, plus the
    definitions of ``packages`` ((name, directory), ...)."""
    store = get_typestore(Stores.ROS2_JAZZY)
    del store.fielddefs["service_msgs/msg/ServiceEventInfo"]  # replaced, not conflicting
    types = parsed(EVENT_INFO, "service_msgs/msg/ServiceEventInfo")
    for pkg, root in packages:
        types.update(definitions(pkg, root))
    store.register(types)
    return store


@pytest.fixture(scope="module")
def store():
    return reference_store((PKG, VENDORED))


def built_hashes(share: Path) -> dict[str, str]:
    """Every type hash in the type descriptions a build installed under ``share``."""
    out = {}
    for path in sorted(share.rglob("*.json")):
        out.update((h["type_name"], h["hash_string"])
                   for h in json.loads(path.read_text())["type_hashes"])
    return out


def test_the_vendored_files_are_upstreams_jazzy_release():
    files = sorted(p.relative_to(VENDORED).as_posix() for p in VENDORED.rglob("*")
                   if p.is_file() and p.name != "package.xml")
    assert files == sorted(UPSTREAM_BLOBS)
    assert {f: blob_id(VENDORED / f) for f in files} == UPSTREAM_BLOBS


def test_the_reference_composition_reproduces_the_wheels_hashes():
    """The reference's reading of ServiceEventInfo and its composition of a service give the
    hashes of the Jazzy wheels' own builds (std_srvs, service_msgs), before it is trusted for
    simulation_interfaces."""
    share = Path(sys.prefix) / "share"
    ref = reference_store(("std_srvs", share / "std_srvs"))
    wheels = built_hashes(share / "std_srvs") | built_hashes(share / "service_msgs")
    assert "std_srvs/srv/SetBool_Event" in wheels and len(wheels) > 10
    assert {name: ref.hash_rihs01(name) for name in wheels} == wheels
    assert get_typestore(Stores.ROS2_JAZZY).hash_rihs01("service_msgs/msg/ServiceEventInfo") \
        != wheels["service_msgs/msg/ServiceEventInfo"]  # why EVENT_INFO is needed


def test_every_built_type_hash_is_the_independently_computed_one(store):
    share = Path(sys.prefix) / "share" / PKG
    built = built_hashes(share)
    ours = {n for n in built if n.startswith(f"{PKG}/")}
    assert len(ours) == 3 + 5 * 4 + 1 + 3 + 2 * 4 + 1  # msgs; srvs' 4 parts; action's 13
    assert {name: store.hash_rihs01(name) for name in built} == built
    # the installed definitions are the vendored ones
    for f in UPSTREAM_BLOBS:
        if f != "LICENSE":
            assert (share / f).read_bytes() == (VENDORED / f).read_bytes()


def plain(value, like):
    """``value``, a message of rclpy or rosbags, as nested dicts and lists of plain values,
    with the fields of ``like``, an rclpy message of its type (rosbags' classes also hold the
    constants as fields)."""
    if hasattr(like, "get_fields_and_field_types"):
        return {f: plain(getattr(value, f), getattr(like, f))
                for f in like.get_fields_and_field_types()}
    if hasattr(value, "tolist"):  # numpy arrays
        return value.tolist()
    if isinstance(value, (list, tuple, array.array)):
        return [plain(v, like[0] if len(like) else None) for v in value]
    return value


def samples() -> list[tuple[str, object]]:
    """(type name, message) with every field set away from its default."""
    uuid = list(range(1, 17))
    result = Result(result=Result.RESULT_INCORRECT_STATE, error_message="not paused: playing")
    features = SimulatorFeatures(features=[SimulatorFeatures.STEP_SIMULATION_ACTION, 300],
                                 spawn_formats=["sdf", ""], custom_info="dt = 1e-05 s")
    A = SimulateSteps.Impl
    return [
        (f"{PKG}/msg/SimulatorFeatures", features),
        (f"{PKG}/srv/GetSimulatorFeatures_Response",
         GetSimulatorFeatures.Response(features=features)),
        (f"{PKG}/srv/GetSimulationState_Response", GetSimulationState.Response(
            state=SimulationState(state=SimulationState.STATE_PAUSED), result=result)),
        (f"{PKG}/srv/SetSimulationState_Request", SetSimulationState.Request(
            state=SimulationState(state=SimulationState.STATE_QUITTING))),
        (f"{PKG}/srv/SetSimulationState_Response", SetSimulationState.Response(result=result)),
        (f"{PKG}/srv/ResetSimulation_Request",
         ResetSimulation.Request(scope=ResetSimulation.Request.SCOPE_STATE)),
        (f"{PKG}/srv/StepSimulation_Request", StepSimulation.Request(steps=2**64 - 1)),
        (f"{PKG}/srv/StepSimulation_Response", StepSimulation.Response(result=result)),
        (f"{PKG}/action/SimulateSteps_SendGoal_Request", A.SendGoalService.Request(
            goal_id=UUID(uuid=uuid), goal=SimulateSteps.Goal(steps=12345))),
        (f"{PKG}/action/SimulateSteps_GetResult_Response", A.GetResultService.Response(
            status=4, result=SimulateSteps.Result(result=result))),
        (f"{PKG}/action/SimulateSteps_FeedbackMessage", A.FeedbackMessage(
            goal_id=UUID(uuid=uuid),
            feedback=SimulateSteps.Feedback(completed_steps=7, remaining_steps=2**40))),
    ]


@pytest.mark.parametrize("name,msg", samples(), ids=[n.split("/", 1)[1] for n, _ in samples()])
def test_messages_round_trip_and_rosbags_reads_and_writes_them(store, name, msg):
    data = serialize_message(msg)
    assert deserialize_message(data, type(msg)) == msg
    theirs = store.deserialize_cdr(data, name)  # rosbags reads what rclpy wrote ...
    assert plain(theirs, msg) == plain(msg, msg) != plain(type(msg)(), msg)
    back = bytes(store.serialize_cdr(theirs, name))  # ... and rclpy what rosbags wrote
    assert deserialize_message(back, type(msg)) == msg


@pytest.mark.ros  # a real ROS 2 graph (own ROS_DOMAIN_ID, localhost only)
def test_the_running_type_supports_announce_the_reference_hashes(store):
    """A node serving every service and the action: the request and reply endpoints and the
    action's feedback topic carry the reference hashes, and the node's type description
    service (what `ros2 interface` and introspection tools ask) knows each service by the
    reference hash of the whole service, and no other."""
    ctx = Context()
    rclpy.init(context=ctx)
    ex = SingleThreadedExecutor(context=ctx)
    try:
        server = Node("sim_interfaces_server", context=ctx)
        ex.add_node(server)
        services = {key: cls for key, cls in BUILT.items() if key.startswith("srv/")}
        for key, cls in services.items():
            server.create_service(cls, f"/test_sim_interfaces/{key}", lambda q, r: r)
        ActionServer(server, SimulateSteps, "/test_sim_interfaces/simulate_steps",
                     lambda goal: SimulateSteps.Result())
        probe = Node("sim_interfaces_probe", context=ctx)
        ex.add_node(probe)

        def announced(topic: str, infos) -> str:
            end = time.monotonic() + 30.0
            while not (found := infos(topic)):
                assert time.monotonic() < end, f"{topic} never appeared"
                ex.spin_once(timeout_sec=0.05)
            return str(found[0].topic_type_hash)

        for key in services:
            name = f"{PKG}/{key}"
            assert announced(f"rq/test_sim_interfaces/{key}Request", lambda t: probe.
                             get_subscriptions_info_by_topic(t, no_mangle=True)) == \
                store.hash_rihs01(f"{name}_Request")
            assert announced(f"rr/test_sim_interfaces/{key}Reply", lambda t: probe.
                             get_publishers_info_by_topic(t, no_mangle=True)) == \
                store.hash_rihs01(f"{name}_Response")
        assert announced("/test_sim_interfaces/simulate_steps/_action/feedback",
                         probe.get_publishers_info_by_topic) == \
            store.hash_rihs01(f"{PKG}/action/SimulateSteps_FeedbackMessage")

        describe = probe.create_client(GetTypeDescription,
                                       "/sim_interfaces_server/get_type_description")
        assert describe.wait_for_service(timeout_sec=30.0)

        def known(name: str, type_hash: str) -> bool:
            future = describe.call_async(GetTypeDescription.Request(type_name=name,
                                                                    type_hash=type_hash))
            ex.spin_until_future_complete(future, timeout_sec=30.0)
            return future.result().successful

        for key in services:
            name = f"{PKG}/{key}"
            assert known(name, store.hash_rihs01(name)), name
            assert not known(name, store.hash_rihs01(f"{name}_Request"))
    finally:
        ex.shutdown()
        rclpy.try_shutdown(context=ctx)


def test_the_build_reads_services_and_actions_with_the_dependencies_rosidl_adds(tmp_path,
                                                                               monkeypatch):
    spec = importlib.util.spec_from_file_location("build_interfaces",
                                                  ROOT / "tools" / "build_interfaces.py")
    tool = importlib.util.module_from_spec(spec)
    monkeypatch.setitem(sys.modules, spec.name, tool)  # its dataclasses look themselves up
    spec.loader.exec_module(tool)
    pkg = tool.read_package(VENDORED)
    assert list(pkg.interfaces) == sorted(f for f in UPSTREAM_BLOBS if f != "LICENSE")
    assert pkg.depends == ("builtin_interfaces", "geometry_msgs", "std_msgs", "action_msgs",
                           "service_msgs")  # package.xml's, then service_msgs
    stray = tmp_path / "pkg"
    (stray / "srv").mkdir(parents=True)
    (stray / "package.xml").write_text((VENDORED / "package.xml").read_text())
    (stray / "srv" / "Notes.txt").write_text("")
    with pytest.raises(tool.BuildError, match=r"srv/Notes.txt is not an interface definition "
                       r"\(allowed: msg/\*\.msg, srv/\*\.srv, action/\*\.action\)"):
        tool.read_package(stray)
