"""``basesense service list|type|call`` and ``basesense param load``'s skip list against live nodes
(arm_sim and ft_estimator launched on their own ROS domain, ended by pid), and the service
command's offline pieces."""
from __future__ import annotations

import re
import signal
from pathlib import Path

import pytest
import yaml

from basesense.ros_env import CommandError
from basesense.service import import_service_type, parse_request, set_fields

ROOT = Path(__file__).resolve().parents[2]

GRAPH = """
env: {RCUTILS_COLORIZED_OUTPUT: "0"}
nodes:
  - {package: arm_sim, executable: arm_sim, params_files: [%(root)s/config/puma550.yaml],
     parameters: {autostart: false}}
  - {package: ft_estimator, executable: ft_estimator, params_files: [%(root)s/config/ft_estimator.yaml]}
"""


def test_request_fields_are_set_or_refused_naming_the_field():
    srv = import_service_type("std_srvs/SetBool")
    assert srv is import_service_type("std_srvs/srv/SetBool")
    assert set_fields(srv.Request(), parse_request("{data: true}")).data is True
    with pytest.raises(CommandError, match="request has no field 'dat'; its fields: data"):
        set_fields(srv.Request(), {"dat": True})
    with pytest.raises(CommandError, match="request.data is boolean; 'yes please' is not"):
        set_fields(srv.Request(), {"data": "yes please"})
    with pytest.raises(CommandError, match="not a service type name"):
        import_service_type("std_srvs/msg/Bool")
    with pytest.raises(CommandError, match="is not valid YAML"):
        parse_request("{data: [}")


@pytest.mark.slow
def test_services_and_param_load_against_live_nodes(tmp_path, ros_env, processes, cli, wait_for):
    """One launched graph for every case (it costs seconds to start): list, type, call (Trigger,
    SetBool, a bad field, a missing service, a service that never answers) and param load."""
    import rclpy
    from std_srvs.srv import Trigger

    (tmp_path / "graph.yaml").write_text(GRAPH % {"root": ROOT})
    run_dir = tmp_path / "run"
    launcher = processes.basesense("launch", str(tmp_path / "graph.yaml"), "--run-dir", str(run_dir),
                                   "--domain-id", str(ros_env.domain_id), name="launch")
    wait_for(lambda: "all 2 nodes are up" in launcher.log.read_text() or launcher.poll() is not None, 120,
             what="graph up")
    assert launcher.poll() is None, launcher.log.read_text()[-3000:]
    for node in yaml.safe_load((run_dir / "processes.yaml").read_text())["nodes"].values():
        processes.watch(node["pid"])

    # list: the nodes' own services with their types
    result = cli("service", "list", "--node", "/arm_sim", "-t", "--no-parameter-services")
    assert result.returncode == 0, result.stderr
    assert result.stdout.splitlines() == [
        "/arm_sim/attach_payload [std_srvs/srv/SetBool]", "/arm_sim/emergency_stop [std_srvs/srv/Trigger]",
        "/arm_sim/enable_surface [std_srvs/srv/SetBool]", "/arm_sim/rearm [std_srvs/srv/Trigger]",
        "/arm_sim/reset [std_srvs/srv/Trigger]", "/arm_sim/start [std_srvs/srv/Trigger]"], result.stdout
    every = cli("service", "list").stdout.splitlines()
    assert "/ft_estimator/tare" in every and "/ft_estimator/list_parameters" in every
    assert cli("service", "type", "/ft_estimator/tare").stdout == "std_srvs/srv/Trigger\n"

    # call: a Trigger (type from the graph), a SetBool with its request, the response printed
    result = cli("service", "call", "/ft_estimator/tare")
    assert result.returncode == 0, result.stderr
    assert yaml.safe_load(result.stdout) == {
        "request": {},
        "response": {"success": True, "message": "no sample yet: the next paired sample will be the tare"}}
    result = cli("service", "call", "/arm_sim/attach_payload", "std_srvs/srv/SetBool", "{data: true}")
    assert result.returncode == 0, result.stderr
    reply = yaml.safe_load(result.stdout)
    assert reply["request"] == {"data": True} and reply["response"]["success"] is True
    assert re.fullmatch(r"payload attached: [0-9.]+ kg", reply["response"]["message"]), reply
    result = cli("service", "call", "/arm_sim/enable_surface", "data: false")  # type from the graph
    assert yaml.safe_load(result.stdout)["response"] == {"success": True, "message": "surface disabled"}

    # call: what goes wrong is one message naming it
    result = cli("service", "call", "/arm_sim/attach_payload", "{dat: true}")
    assert result.returncode == 1
    assert result.stderr == "basesense service: error: request has no field 'dat'; its fields: data\n"
    result = cli("service", "call", "/arm_sim/attach_payload", "std_srvs/Trigger")
    assert result.stderr == ("basesense service: error: service /arm_sim/attach_payload is of type "
                             "std_srvs/srv/SetBool, not std_srvs/Trigger\n")
    result = cli("service", "call", "/arm_sim/atach_payload", "--timeout", "2")
    assert result.returncode == 1
    assert result.stderr == (f"basesense service: error: service '/arm_sim/atach_payload' not found in ROS "
                             f"domain {ros_env.domain_id} within 2 s; did you mean /arm_sim/attach_payload?\n")
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=ros_env.domain_id)
    try:  # a server that is never spun: discovered, never answers
        mute = rclpy.create_node("mute", context=context, enable_rosout=False)
        mute.create_service(Trigger, "~/ping", lambda request, response: response)
        result = cli("service", "call", "/mute/ping", "--timeout", "3")
        assert result.returncode == 1
        assert result.stderr == "basesense service: error: no reply to /mute/ping within 3 s\n"
        mute.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)

    # param load: what it skipped and why
    params = tmp_path / "p.yaml"
    params.write_text("ft_estimator:\n  ros__parameters:\n    mode: tare\n    robot: puma550\n"
                      "    sensor_frame: link_1\n    mdoe: dynamic\n")
    result = cli("param", "load", "/ft_estimator", str(params))
    assert result.returncode == 1
    assert result.stdout == "Set parameter mode successful\n"
    assert result.stderr == (
        f"basesense param: error: 2 parameter(s) not set; skipped 3 of the 4 parameter(s) of {params} on "
        f"/ft_estimator:\n"
        f"  sensor_frame: read-only (fixed at start-up, the node keeps base_ft_sensor; restart it with "
        f"--params-file to change it)\n"
        f"  mdoe: not declared on /ft_estimator (did you mean 'mode'?)\n"
        f"  robot: read-only, value unchanged (puma550)\n")
    assert cli("param", "get", "/ft_estimator", "mode", "--hide-type").stdout == "tare\n"
    params.write_text("ft_estimator:\n  ros__parameters: {mode: static, robot: puma550}\n")
    result = cli("param", "load", "/ft_estimator", str(params))
    assert result.returncode == 0, result.stderr
    assert result.stderr == (f"skipped 1 of the 2 parameter(s) of {params} on /ft_estimator:\n"
                             f"  robot: read-only, value unchanged (puma550)\n")

    assert processes.stop(launcher, signal.SIGINT) == 0
