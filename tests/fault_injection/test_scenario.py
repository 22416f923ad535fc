"""Scenario files: every file in config/faults/ reads, and a bad one is refused with one message naming the
file, the key and what was expected."""
import math
from pathlib import Path

import pytest

from fault_injection import ScenarioError, load_scenario, scenario_from_dict

ROOT = Path(__file__).resolve().parents[2]
FILES = sorted(p for p in (ROOT / "config" / "faults").glob("*.yaml") if not p.name.endswith(".graph.yaml"))


def test_the_shipped_scenarios_cover_every_class_and_read():
    from fault_injection import FAULT_CLASSES

    classes = set()
    for path in FILES:
        classes |= set(load_scenario(path).classes)
    assert classes == set(FAULT_CLASSES)


def test_defaults_and_fields():
    sc = scenario_from_dict({"faults": [
        {"class": "spike", "onset": 1, "axis": "torque.z", "size": 3},
        {"class": "stuck", "onset": 1, "duration": 2},
        {"class": "kill_node", "onset": 4, "node": "ft_estimator"},
        {"class": "nan", "onset": 1, "duration": 1, "axis": "force.x", "value": "-inf"},
        {"class": "dropout", "onset": 0, "duration": math.inf, "name": "cut"}]})
    spike, stuck, kill, nan, cut = sc.faults
    assert spike.duration == 0.0 and spike.axes == (5,) and spike.size == 3.0
    assert stuck.axes == (0, 1, 2, 3, 4, 5)
    assert math.isinf(kill.duration) and kill.node == "ft_estimator"
    assert nan.value == -math.inf and cut.name == "cut" and math.isinf(cut.end)
    assert sc.seed == 0 and spike.name == "spike-0"


BAD = [
    ({"faults": [{"class": "glitch", "onset": 1}]}, "faults[0].class: 'glitch' is not a fault class"),
    ({"faults": [{"class": "offset", "onset": 1, "duration": 1, "axis": "torque.w", "size": 1}]},
     "faults[0].axis: 'torque.w' is not an axis"),
    ({"faults": [{"class": "offset", "onset": 1, "axis": "torque.z", "size": 1}]}, "faults[0]: class offset needs duration"),
    ({"faults": [{"class": "offset", "duration": 1, "axis": "torque.z", "size": 1}]}, "faults[0].onset: required"),
    ({"faults": [{"class": "offset", "onset": -1, "duration": 1, "axis": "torque.z", "size": 1}]},
     "faults[0].onset: must be >= 0"),
    ({"faults": [{"class": "offset", "onset": 1, "duration": 1, "axis": "torque.z", "size": "1e7"}]},
     "write 1.0e+7"),
    ({"faults": [{"class": "spike", "onset": 1, "axis": "torque.z", "size": 1, "sise": 2}]},
     "faults[0]: unknown key(s) sise for class spike"),
    ({"faults": [{"class": "noise", "onset": 1, "duration": 1, "axis": "force.x", "size": -1}]},
     "faults[0].size: must be >= 0"),
    ({"faults": [{"class": "stale_stamp", "onset": 1, "duration": 1, "size": 0}]}, "needs a lag > 0 s"),
    ({"faults": [{"class": "nan", "onset": 1, "duration": 1, "axis": "force.x", "value": 3}]},
     "faults[0].value: expected nan, inf or -inf"),
    ({"faults": [{"class": "stray_command", "onset": 1, "duration": 1, "size": 1, "joint": 2, "length": 2}]},
     "faults[0].joint: index 2 does not fit a command of 2 entries"),
    ({"faults": [{"class": "stray_command", "onset": 1, "duration": 1, "size": 1, "rate": 0}]},
     "faults[0].rate: must be > 0"),
    ({"faults": [{"class": "kill_node", "onset": 1}]}, "faults[0]: class kill_node needs node"),
    ({"faults": [{"class": "dropout", "onset": 1, "duration": 1, "name": "a"},
                 {"class": "dropout", "onset": 2, "duration": 1, "name": "a"}]}, "the name(s) a are used twice"),
    ({"faults": {"class": "dropout"}}, "faults: expected a list"),
    ({"faults": [], "sed": 3}, "unknown top-level key(s) sed"),
    ({"faults": [], "seed": -1}, "seed: expected a whole number >= 0"),
    ([1, 2], "expected a mapping with a 'faults:' list"),
]


@pytest.mark.parametrize("data, message", BAD)
def test_bad_scenarios_are_refused_naming_the_source_and_key(data, message):
    with pytest.raises(ScenarioError) as err:
        scenario_from_dict(data, "my.yaml")
    assert str(err.value).startswith("my.yaml: ") and message in str(err.value)


def test_file_errors_name_the_file(tmp_path):
    with pytest.raises(ScenarioError, match="scenario file '.*missing.yaml' not found"):
        load_scenario(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("faults: [\n")
    with pytest.raises(ScenarioError, match=f"{bad}: line 2, column 1: not valid YAML"):
        load_scenario(bad)
    empty = tmp_path / "empty.yaml"
    empty.write_text("")
    with pytest.raises(ScenarioError, match=f"{empty}: faults: expected a list"):
        load_scenario(empty)
