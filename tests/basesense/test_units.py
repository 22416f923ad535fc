"""Fast tests of the basesense command pieces that need no DDS traffic."""

from __future__ import annotations

import signal

import pytest
import yaml

from basesense import cli
from basesense.graph import Graph, NodeSpec, format_param_value
from basesense.param import (BOOL, DOUBLE, DOUBLE_ARRAY, INTEGER, STRING, _node_keys_match,
                             conform_value, params_file_text, parse_value, read_params_file,
                             value_to_python)
from basesense.record import MessageDefinitions
from basesense.ros_env import CommandError, full_node_name, reserve_domain_id
from basesense.topic import RateWindow, format_message, import_message_type, message_to_dict


# -- cli ------------------------------------------------------------------------------------------
def test_every_command_is_registered():
    parser = cli.build_parser()
    choices = parser._subparsers._group_actions[0].choices
    assert set(cli.COMMAND_MODULES) <= set(choices)


def test_no_command_prints_help_and_fails(capsys):
    assert cli.main([]) == 2
    assert "usage: basesense" in capsys.readouterr().err


# -- run: ament index lookups --------------------------------------------------------------------
def test_unknown_package_lists_the_packages(ros_env, capsys):
    assert cli.main(["run", "no_such_pkg", "talker"]) == 1
    err = capsys.readouterr().err
    assert "package 'no_such_pkg' not found" in err
    assert "bs_fixture" in err  # the packages that exist are listed


def test_unknown_executable_lists_the_executables(ros_env, capsys):
    assert cli.main(["run", "bs_fixture", "talk"]) == 1
    err = capsys.readouterr().err
    assert "no executable 'talk' in package 'bs_fixture'" in err
    assert "listener, sleeper, talker" in err
    assert "README" not in err  # not executable


def test_run_execs_the_executable_with_its_arguments(ros_env, processes, wait_for):
    proc = processes.basesense("run", "bs_fixture", "sleeper", "a", "--ros-args", "-p", "x:=1",
                               name="run")
    wait_for(lambda: "sleeper up" in proc.log.read_text(), 30, what="sleeper output")
    assert "sleeper up ['a', '--ros-args', '-p', 'x:=1']" in proc.log.read_text()
    # exec: the basesense process became the executable (same pid); it ignores SIGINT
    assert processes.stop(proc, signal.SIGTERM) == -signal.SIGTERM


def test_run_finds_executable_like_ros2_run(ros_env):
    from basesense.run import find_executable

    path = find_executable("bs_fixture", "talker")
    assert path == ros_env.prefix / "lib" / "bs_fixture" / "talker"


# -- graph files ----------------------------------------------------------------------------------
GRAPH = """
env: {GLOBAL: "1"}
nodes:
  - package: bs_fixture
    executable: talker
    name: talker2
    namespace: arm
    params_files: [talker.yaml]
    parameters: {gain: 2, rate_hz: 10.0, label: "a b", flags: [true, false], nested: {k: 1.5}}
    remappings: {value: /arm/value}
    env: {LOCAL: x}
    args: [--flag]
  - {package: bs_fixture, executable: listener}
"""


def test_graph_file_to_command_lines(tmp_path, ros_env):
    (tmp_path / "g.yaml").write_text(GRAPH)
    (tmp_path / "talker.yaml").write_text("talker2: {ros__parameters: {gain: 2.0}}\n")
    graph = Graph.load(tmp_path / "g.yaml")
    talker, listener = graph.nodes
    assert graph.env == {"GLOBAL": "1"}
    assert talker.full_name == "/arm/talker2" and listener.name == "listener"
    assert talker.env == {"LOCAL": "x"}
    assert talker.ros_args() == [
        "--flag", "--ros-args", "-r", "__node:=talker2", "-r", "__ns:=/arm",
        "--params-file", str(tmp_path / "talker.yaml"),
        "-p", "gain:=2", "-p", "rate_hz:=10.0", "-p", "label:=a b", "-p", "flags:=[true, false]",
        "-p", "nested.k:=1.5", "-r", "value:=/arm/value"]
    assert listener.command()[0] == str(ros_env.prefix / "lib/bs_fixture/listener")


@pytest.mark.parametrize("text, message", [
    ("nodes: []", "no nodes"),
    ("nodes: [{package: p}]", "'executable' is required"),
    ("nodes: [{package: p, executable: e, nmae: x}]", "unknown key(s) nmae"),
    ("nodes: [{package: p, executable: e}, {package: q, executable: e}]", "two nodes are named"),
    ("node: []", "unknown top-level key(s) node"),
    ("nodes: [{package: p, executable: e, params_files: [a.yaml, nope.yaml]}]",
     "nodes[0].params_files[1]: params file '{tmp}/nope.yaml' does not exist"),
])
def test_graph_file_errors(tmp_path, text, message):
    (tmp_path / "g.yaml").write_text(text)
    (tmp_path / "a.yaml").write_text("e: {ros__parameters: {}}\n")
    with pytest.raises(CommandError) as err:
        Graph.load(tmp_path / "g.yaml")
    assert message.replace("{tmp}", str(tmp_path.resolve())) in str(err.value)


def test_launch_with_unknown_executable_starts_nothing(tmp_path, ros_env, capsys):
    (tmp_path / "g.yaml").write_text("nodes: [{package: bs_fixture, executable: nope}]")
    assert cli.main(["launch", str(tmp_path / "g.yaml"), "--run-dir", str(tmp_path / "r")]) == 1
    err = capsys.readouterr().err
    assert ("no executable 'nope' in package 'bs_fixture'; executables: listener, sleeper, "
            "talker") in err


@pytest.mark.parametrize("value, text", [
    (1.0, "1.0"), (12.0, "12.0"), (1e-5, "1.0e-05"), (-2.5e20, "-2.5e+20"), (3, "3"),
    (True, "true"), ("abc", "abc"), ("12", "'12'"), ("true", "'true'"), ("", "''"),
    ([1.0, 2.0], "[1.0, 2.0]"), (float("inf"), ".inf"),
])
def test_format_param_value_keeps_types(value, text):
    assert format_param_value(value) == text
    assert yaml.safe_load(text) == value


def test_node_spec_defaults_name_to_executable():
    assert NodeSpec("p", "exe").ros_args() == ["--ros-args", "-r", "__node:=exe"]


# -- parameter values -----------------------------------------------------------------------------
@pytest.mark.parametrize("text, kind, value", [
    ("12", INTEGER, 12), ("12.0", DOUBLE, 12.0), ("true", BOOL, True), ("abc", STRING, "abc"),
    ("[1.0, 2.0]", DOUBLE_ARRAY, [1.0, 2.0]), ("[1, 2.5]", DOUBLE_ARRAY, [1.0, 2.5]),
])
def test_parse_value_like_ros2_param(text, kind, value):
    parsed = parse_value(text)
    assert parsed.type == kind and value_to_python(parsed) == value


def _descriptor(kind, read_only=False):
    from rcl_interfaces.msg import ParameterDescriptor

    return ParameterDescriptor(name="gain", type=kind, read_only=read_only)


def test_integer_for_double_parameter_becomes_double():
    value = conform_value(parse_value("3"), _descriptor(DOUBLE), "gain", "/talker", "3")
    assert value.type == DOUBLE and value.double_value == 3.0


def test_bad_value_type_names_the_expected_type():
    with pytest.raises(CommandError) as err:
        conform_value(parse_value("abc"), _descriptor(DOUBLE), "gain", "/talker", "abc")
    assert str(err.value) == ("parameter 'gain' of /talker is a double, but 'abc' is a string; "
                              "give a double such as 1.0")
    with pytest.raises(CommandError, match="is an integer, but '1.5' is a double"):
        conform_value(parse_value("1.5"), _descriptor(INTEGER), "gain", "/talker", "1.5")
    with pytest.raises(CommandError, match="read-only"):
        conform_value(parse_value("1.5"), _descriptor(DOUBLE, True), "gain", "/talker", "1.5")


def test_params_file_round_trip(tmp_path):
    text = params_file_text("/talker", {"gain": 12.0, "count": 3, "a.b": [1.0, 2.0],
                                        "label": "x", "on": True})
    assert "gain: 12.0" in text  # a double keeps its decimal point
    path = tmp_path / "p.yaml"
    path.write_text(text)
    assert read_params_file(path, "/talker") == {"gain": 12.0, "count": 3, "a.b": [1.0, 2.0],
                                                 "label": "x", "on": True}


def test_params_file_node_keys():
    assert _node_keys_match("talker", "/talker")
    assert _node_keys_match("/**", "/arm/talker")
    assert _node_keys_match("/arm/*", "/arm/talker")
    assert not _node_keys_match("/arm/*", "/talker")
    assert not _node_keys_match("/talk", "/talker")


def test_params_file_without_the_node(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text("/other:\n  ros__parameters: {gain: 1.0}\n")
    with pytest.raises(CommandError, match="has no parameters for /talker; it has: /other"):
        read_params_file(path, "/talker")


# -- messages -------------------------------------------------------------------------------------
def test_message_to_dict_and_yaml():
    from sensor_msgs.msg import JointState

    msg = JointState(name=["j1"], position=[1.5], velocity=[2.0])
    msg.header.stamp.sec = 7
    data = message_to_dict(msg)
    assert data == {"header": {"stamp": {"sec": 7, "nanosec": 0}, "frame_id": ""},
                    "name": ["j1"], "position": [1.5], "velocity": [2.0], "effort": []}
    assert yaml.safe_load(format_message(msg)) == data
    assert format_message(msg, "position") == "- 1.5"
    assert format_message(msg, "header.stamp.sec") == "7"


def test_import_message_type_by_name():
    from std_msgs.msg import Float64

    assert import_message_type("std_msgs/msg/Float64") is Float64
    assert import_message_type("std_msgs/Float64") is Float64
    with pytest.raises(CommandError, match="cannot import message type 'nope_msgs/msg/X'"):
        import_message_type("nope_msgs/msg/X")


def test_message_definitions_from_typestore_and_msg_files(fixture_prefix):
    defs = MessageDefinitions([fixture_prefix])
    msgdef, rihs = defs.get("sensor_msgs/msg/JointState")
    assert msgdef.startswith("std_msgs/Header header") and rihs.startswith("RIHS01_")
    msgdef, rihs = defs.get("bs_fixture/msg/Sample")  # only in share/bs_fixture/msg/*.msg
    assert "MSG: bs_fixture/Gain" in msgdef and "MSG: std_msgs/Header" in msgdef
    assert rihs.startswith("RIHS01_")
    with pytest.raises(CommandError, match="no definition for message type bs_fixture/msg/Nope"):
        defs.get("bs_fixture/msg/Nope")


def test_rate_window():
    window = RateWindow(10)
    for i in range(30):
        window.add(i * 0.05)
    stats = window.stats()
    assert stats["window"] == 10 and stats["rate"] == pytest.approx(20.0)


# -- domains, names -------------------------------------------------------------------------------
def test_domain_reservations_are_exclusive():
    with reserve_domain_id() as first:
        assert 1 <= first.domain_id <= 101 and first.locked
        with reserve_domain_id() as second:
            assert second.domain_id != first.domain_id
        with reserve_domain_id(first.domain_id) as same:  # asked for explicitly: given, unlocked
            assert same.domain_id == first.domain_id


def test_full_node_name():
    assert full_node_name("talker") == "/talker"
    assert full_node_name("talker", "/arm/") == "/arm/talker"
    assert full_node_name("/x/y") == "/x/y"


# -- bags without DDS -----------------------------------------------------------------------------
def test_record_refuses_an_existing_bag_path(tmp_path, capsys):
    bag = tmp_path / "bag"
    bag.mkdir()
    assert cli.main(["record", "-o", str(bag), "--all"]) == 1
    assert f"bag path '{bag}' already exists" in capsys.readouterr().err


def test_record_needs_topics_or_all(tmp_path, capsys):
    assert cli.main(["record", "-o", str(tmp_path / "b")]) == 1
    assert "name the topics to record, or give --all" in capsys.readouterr().err


def test_bag_info_errors(tmp_path, capsys):
    assert cli.main(["bag", "info", str(tmp_path / "missing")]) == 1
    assert "missing: no such bag" in capsys.readouterr().err
    (tmp_path / "empty").mkdir()
    assert cli.main(["bag", "info", str(tmp_path / "empty")]) == 1
    assert "empty: metadata.yaml: missing: not a rosbag2 bag folder" in capsys.readouterr().err


def test_bag_info_of_a_written_bag(tmp_path, capsys):
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    Float64 = store.types["std_msgs/msg/Float64"]
    with Writer(tmp_path / "b", version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        conn = writer.add_connection("/value", "std_msgs/msg/Float64", typestore=store)
        for i in range(3):
            writer.write(conn, 1_000_000_000 + i * 500_000_000,
                         store.serialize_cdr(Float64(data=float(i)), "std_msgs/msg/Float64"))
    assert cli.main(["bag", "info", str(tmp_path / "b")]) == 0
    out = capsys.readouterr().out
    assert "Storage id:        mcap" in out
    assert "Duration:          1.000000000s" in out
    assert "Messages:          3" in out
    assert "Topic: /value | Type: std_msgs/msg/Float64 | Count: 3" in out
    assert "(1.000000000)" in out and "(2.000000000)" in out  # start, end


def test_process_groups_of_a_graph():
    from basesense.graph import Graph

    g = Graph.from_dict({"nodes": [
        {"package": "p", "executable": "a", "name": "a", "process": "loop"},
        {"package": "p", "executable": "b", "name": "b", "process": "loop"},
        {"package": "p", "executable": "c", "name": "c"}]})
    assert {k: [n.name for n in v] for k, v in g.processes().items()} == {"loop": ["a", "b"], "c": ["c"]}
    assert {k: [n.name for n in v] for k, v in g.processes(compose=True).items()} == {"loop": ["a", "b"], "graph": ["c"]}
    with pytest.raises(CommandError, match="unknown key"):
        Graph.from_dict({"nodes": [{"package": "p", "executable": "a", "procss": "x"}]})
    with pytest.raises(CommandError, match="takes no 'args' or 'env'"):
        Graph.from_dict({"nodes": [{"package": "p", "executable": "a", "process": "g", "args": ["-v"]},
                                   {"package": "p", "executable": "b", "process": "g"}]}).processes()
