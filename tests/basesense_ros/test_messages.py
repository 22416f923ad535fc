"""basesense_ros.messages: an actuator's safety_state read the one way both controllers read it."""
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue

from basesense_ros.messages import actuator_state


def test_actuator_state_gives_state_since_and_reason():
    msg = DiagnosticStatus(level=DiagnosticStatus.ERROR, message="2 publishers on effort_command",
                           values=[KeyValue(key="state", value="refusing"), KeyValue(key="since", value="1.25")])
    assert actuator_state(msg, 9.0) == ("refusing", 1.25, "2 publishers on effort_command")


def test_an_unreadable_or_missing_since_is_now_and_a_missing_state_empty():
    msg = DiagnosticStatus(message="x", values=[KeyValue(key="since", value="soon")])
    assert actuator_state(msg, 3.5) == ("", 3.5, "x")
    assert actuator_state(DiagnosticStatus(), 2.0) == ("", 2.0, "")
