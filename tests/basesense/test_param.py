"""``basesense param`` against the fixture talker, end to end over DDS."""

from __future__ import annotations

import pytest
import yaml

pytestmark = pytest.mark.slow


@pytest.fixture
def talker(ros_env, processes, cli, wait_for):
    """A running fixture talker (gain 1.0), ready to answer parameter calls."""
    proc = processes.fixture_node("talker")
    wait_for(lambda: cli("param", "list", "/talker", "--timeout", "5").returncode == 0, 60,
             what="talker parameter services")
    return proc


def _echo_value(cli) -> float:
    result = cli("topic", "echo", "/value", "--once", "--field", "data", "--timeout", "10")
    assert result.returncode == 0, result.stderr
    return float(result.stdout.split("\n")[0])


def test_get_list_describe(talker, cli):
    result = cli("param", "list", "/talker")
    assert result.returncode == 0, result.stderr
    names = result.stdout.split()
    assert {"gain", "rate_hz", "label", "count", "use_sim_time"} <= set(names)

    result = cli("param", "list", "talker", "--param-type")
    assert "  gain (type: double)" in result.stdout.splitlines()

    result = cli("param", "get", "/talker", "gain")
    assert (result.returncode, result.stdout) == (0, "Double value is: 1.0\n")
    assert cli("param", "get", "/talker", "label", "--hide-type").stdout == "fixture\n"
    assert cli("param", "get", "/talker", "count").stdout == "Integer value is: 3\n"

    result = cli("param", "describe", "/talker", "gain")
    assert result.returncode == 0, result.stderr
    assert result.stdout.splitlines() == [
        "Parameter name: gain", "  Type: double", "  Description: value published on 'value'",
        "  Constraints:", "    Min value: 0.0", "    Max value: 10.0"]


def test_set_changes_what_the_talker_publishes(talker, cli):
    assert _echo_value(cli) == 1.0
    result = cli("param", "set", "/talker", "gain", "4.5")
    assert (result.returncode, result.stdout) == (0, "Set parameter successful\n"), result.stderr
    assert _echo_value(cli) == 4.5
    # an integer for a double parameter is taken as the double
    assert cli("param", "set", "/talker", "gain", "2").returncode == 0
    assert _echo_value(cli) == 2.0


def test_set_refused_by_the_node_prints_its_reason(talker, cli):
    result = cli("param", "set", "/talker", "gain", "7.0")
    assert result.returncode == 1
    assert result.stderr.strip() == (
        "basesense param: error: /talker refused gain = 7.0: gain above 5 is unsafe")
    result = cli("param", "set", "/talker", "gain", "11.0")  # outside the declared range
    assert result.returncode == 1 and "out of range" in result.stderr
    assert cli("param", "get", "/talker", "gain", "--hide-type").stdout == "1.0\n"


def test_set_bad_value_type_names_the_expected_type(talker, cli):
    result = cli("param", "set", "/talker", "gain", "fast")
    assert result.returncode == 1
    assert result.stderr.strip() == (
        "basesense param: error: parameter 'gain' of /talker is a double, but 'fast' is a "
        "string; give a double such as 1.0")
    result = cli("param", "set", "/talker", "count", "2.5")
    assert result.returncode == 1
    assert ("parameter 'count' of /talker is an integer, but '2.5' is a double; give an integer "
            "such as 3") in result.stderr
    result = cli("param", "set", "/talker", "gian", "1.0")
    assert result.returncode == 1
    assert ("parameter 'gian' is not declared on /talker (did you mean 'gain'?); parameters: count, gain,"
            in result.stderr)


def test_node_not_found_lists_the_nodes(talker, cli):
    result = cli("param", "get", "/tlaker", "gain", "--timeout", "6")
    assert result.returncode == 1
    assert "node '/tlaker' not found in ROS domain" in result.stderr
    assert "nodes: /talker" in result.stderr


def test_dump_reloads_with_params_file(talker, tmp_path, processes, cli, wait_for):
    assert cli("param", "set", "/talker", "gain", "3.5").returncode == 0
    assert cli("param", "set", "/talker", "label", "dumped").returncode == 0
    dump = tmp_path / "talker.yaml"
    result = cli("param", "dump", "/talker", "--output", str(dump))
    assert result.returncode == 0, result.stderr
    text = dump.read_text()
    assert "gain: 3.5" in text and "rate_hz: 20.0" in text  # doubles with a decimal point
    dumped = yaml.safe_load(text)["/talker"]["ros__parameters"]
    assert cli("param", "dump", "/talker").stdout == text  # stdout gives the same

    processes.stop(talker)
    processes.fixture_node("talker", "--params-file", str(dump), name="talker2")
    wait_for(lambda: cli("param", "get", "/talker", "gain", "--hide-type").stdout == "3.5\n",
             60, what="restarted talker")
    reloaded = yaml.safe_load(cli("param", "dump", "/talker").stdout)["/talker"]["ros__parameters"]
    assert reloaded == dumped
    assert _echo_value(cli) == 3.5


def test_load_applies_a_params_file(talker, tmp_path, cli):
    path = tmp_path / "p.yaml"
    path.write_text("/**:\n  ros__parameters: {count: 9}\n"
                    "talker:\n  ros__parameters: {gain: 4.0, label: loaded}\n")
    result = cli("param", "load", "/talker", str(path))
    assert result.returncode == 0, result.stderr
    assert cli("param", "get", "/talker", "gain", "--hide-type").stdout == "4.0\n"
    assert cli("param", "get", "/talker", "count", "--hide-type").stdout == "9\n"
    assert cli("param", "get", "/talker", "label", "--hide-type").stdout == "loaded\n"

    path.write_text("talker:\n  ros__parameters: {gain: 6.0}\n")
    result = cli("param", "load", "/talker", str(path))
    assert result.returncode == 1 and "gain: gain above 5 is unsafe" in result.stderr
