"""basesense service list|type|call: the services of the running nodes (like ros2 service).

list prints every service in the graph (with -t its type), or with --node those of one node; type
prints a service's type; call sends one request and prints the request and the response as YAML:

    basesense service list -t --node /arm_sim
    basesense service call /ft_estimator/tare
    basesense service call /arm_sim/attach_payload std_srvs/srv/SetBool "{data: true}"
    basesense service call /arm_sim/enable_surface "{data: false}"

The type is taken from the graph when it is not given (std_srvs/Trigger and std_srvs/srv/Trigger
are the same). The request is a YAML mapping of the request's fields (nested mappings for nested
messages, omitted fields keep their defaults); an unknown field or a value of the wrong type is
refused naming the field. The nodes' own services are std_srvs: Trigger (arm_sim ~/start, ~/reset,
~/emergency_stop, ~/rearm; joint_controller and force_controller ~/emergency_stop, ~/rearm;
ft_estimator ~/tare; identification ~/start) and SetBool (arm_sim ~/attach_payload,
~/enable_surface). The exit status is 0 once a response came, whatever it says (as ros2 service
call); a service that does not appear, or does not answer, within --timeout seconds is an error
naming it (and the nearest service name).
"""

from __future__ import annotations

import argparse
import importlib
import sys
from typing import Any

import yaml

from .ros_env import CommandError, RosSession, add_ros_arguments, full_node_name
from .topic import format_message, message_to_dict


def import_service_type(type_name: str):
    """The Python class of ``pkg/srv/Type`` (``pkg/Type`` also accepted)."""
    parts = type_name.strip("/").split("/")
    if len(parts) == 2:
        parts = [parts[0], "srv", parts[1]]
    if len(parts) != 3 or not all(parts) or parts[1] != "srv":
        raise CommandError(f"{type_name!r} is not a service type name like std_srvs/srv/Trigger")
    package, _, name = parts
    try:
        cls = getattr(importlib.import_module(f"{package}.srv"), name)
    except (ImportError, AttributeError):
        raise CommandError(f"cannot import service type {type_name!r}: is the Python package "
                           f"{package!r} installed in this environment?") from None
    if not hasattr(cls, "Request"):
        raise CommandError(f"{type_name!r} is not a service type")
    return cls


def _field_names(msg) -> list[str]:
    return list(msg.get_fields_and_field_types())


def set_fields(msg, values: Any, where: str = "request"):
    """``msg`` with the fields of the mapping ``values`` set; CommandError naming a bad field."""
    if values is None:
        return msg
    if not isinstance(values, dict):
        raise CommandError(f"the {where} must be a YAML mapping of its fields "
                           f"({', '.join(_field_names(msg)) or 'none'}), got {values!r}")
    fields = msg.get_fields_and_field_types()
    for name, value in values.items():
        if name not in fields:
            raise CommandError(f"{where} has no field {name!r}; its fields: "
                               f"{', '.join(fields) or '(none)'}")
        current = getattr(msg, name)
        if hasattr(current, "get_fields_and_field_types"):
            set_fields(current, value, f"{where}.{name}")
            continue
        kind = fields[name]
        if kind in ("float", "double") and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if not _scalar_fits(kind, value):
            raise CommandError(f"{where}.{name} is {kind}; {value!r} is not")
        try:
            setattr(msg, name, value)
        except (AssertionError, TypeError, ValueError):
            raise CommandError(f"{where}.{name} is {kind}; {value!r} is not") from None
    return msg


_INTEGERS = {"byte", "octet", "char", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64"}


def _scalar_fits(kind: str, value: Any) -> bool:
    """Whether ``value`` has the Python type of a scalar field of ROS type ``kind`` (the generated
    setters do not check all of them: a boolean field takes any object)."""
    if kind == "boolean":
        return isinstance(value, bool)
    if kind in _INTEGERS:
        return isinstance(value, int) and not isinstance(value, bool)
    if kind in ("float", "double"):
        return isinstance(value, float)
    if kind.startswith(("string", "wstring")):
        return isinstance(value, str)
    return True  # sequences, arrays: the setter checks them


def parse_request(text: str | None) -> Any:
    """The request's YAML text as Python (None: every field at its default)."""
    if text is None or not text.strip():
        return None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise CommandError(f"the request {text!r} is not valid YAML: {exc}") from None


def services(session: RosSession, node: str | None = None) -> dict[str, list[str]]:
    """``{service: [types]}`` of the graph, or of one node (full name)."""
    if node is None:
        return dict(session.node.get_service_names_and_types())
    namespace, _, name = full_node_name(node).rpartition("/")
    return dict(session.node.get_service_names_and_types_by_node(name, namespace or "/"))


def _not_found(session: RosSession, service: str, timeout: float) -> CommandError:
    from basesense_ros.params import nearest

    _settle(session, max(timeout, 5.0))  # the names offered are those of a settled graph, not a half-discovered one
    known = sorted(services(session))
    near = nearest(service, known)
    hint = (f"; did you mean {near}?" if near else
            f"; services: {', '.join(s for s in known if not _is_parameter_service(s)) or '(none)'}")
    return CommandError(f"service {service!r} not found in ROS domain {session.domain_id} within "
                        f"{timeout:g} s{hint}")


PARAMETER_SERVICES = ("describe_parameters", "get_parameter_types", "get_parameters",
                      "list_parameters", "set_parameters", "set_parameters_atomically",
                      "get_type_description")


def _is_parameter_service(name: str) -> bool:
    return name.rsplit("/", 1)[-1] in PARAMETER_SERVICES


def wait_for_service(session: RosSession, service: str, timeout: float) -> str:
    """The type of ``service`` once it is in the graph; else a CommandError with the nearest names."""
    if not session.spin_until(lambda: service in services(session), timeout):
        raise _not_found(session, service, timeout)
    types = services(session)[service]
    if len(types) > 1:
        print(f"warning: {service} has several types {types}; using {types[0]}", file=sys.stderr)
    return types[0]


def _canonical(type_name: str) -> str:
    """``std_srvs/Trigger`` -> ``std_srvs/srv/Trigger``."""
    parts = type_name.strip("/").split("/")
    return "/".join([parts[0], "srv", parts[1]]) if len(parts) == 2 else "/".join(parts)


def _full_service(name: str) -> str:
    return name if name.startswith("/") else "/" + name


# -- commands ---------------------------------------------------------------------------------
def _list(args: argparse.Namespace) -> int:
    with RosSession("service", args.domain_id) as session:
        if args.node:
            session.require_node(args.node, args.timeout)
        _settle(session, args.timeout)
        found = services(session, args.node)
        for name, types in sorted(found.items()):
            if args.no_parameter_services and _is_parameter_service(name):
                continue
            if "/_" in name and not args.include_hidden_services:
                continue
            print(f"{name} [{', '.join(types)}]" if args.show_types else name)
    return 0


#: s without a change in the graph's nodes and services before ``list`` prints: Fast DDS here
#: announced a second node's services 1.1 s after the first node's (0.5 s missed them)
QUIET = 1.5


def _settle(session: RosSession, max_seconds: float, quiet: float = QUIET) -> None:
    """:meth:`RosSession.settle` with the services in the picture: wait until nodes and services
    have not changed for ``quiet`` s (at most ``max_seconds``)."""
    import time

    end = time.monotonic() + max_seconds
    seen, changed = None, time.monotonic()
    while time.monotonic() < end:
        now_seen = (tuple(session.node_names()), tuple(sorted(services(session))))
        if now_seen != seen:
            seen, changed = now_seen, time.monotonic()
        elif seen[0] and time.monotonic() - changed >= quiet:
            return
        session.spin_once(0.05)


def _type(args: argparse.Namespace) -> int:
    service = _full_service(args.service)
    with RosSession("service", args.domain_id) as session:
        print(wait_for_service(session, service, args.timeout))
    return 0


def call_service(session: RosSession, service: str, type_name: str | None, request: Any,
                 timeout: float):
    """Send one request to ``service``; ``(request message, response message)``."""
    offered = wait_for_service(session, service, timeout)
    if type_name is not None and _canonical(type_name) != offered:
        raise CommandError(f"service {service} is of type {offered}, not {type_name}")
    type_name = type_name or offered
    srv = import_service_type(type_name)
    message = set_fields(srv.Request(), request)
    client = session.node.create_client(srv, service)
    try:
        if not session.spin_until(client.service_is_ready, timeout):
            raise _not_found(session, service, timeout)
        response = session.call(client.call_async(message), timeout, service)
    finally:
        session.node.destroy_client(client)
    return message, response


def _split_call_arguments(args: argparse.Namespace) -> tuple[str | None, str | None]:
    """``call <service> [<type>] [<request>]``: one extra argument is the request when it reads as
    a YAML mapping (``{data: true}``, ``data: true``), else the type."""
    extra = list(args.rest)
    if len(extra) > 2:
        raise CommandError(f"call takes <service> [<type>] [<request>], got {len(extra) + 1} "
                           f"arguments: {' '.join([args.service, *extra])}")
    if len(extra) == 2:
        return extra[0], extra[1]
    if len(extra) == 1:
        text = extra[0]
        looks_like_request = text.lstrip().startswith("{") or ":" in text
        return (None, text) if looks_like_request else (text, None)
    return None, None


def _call(args: argparse.Namespace) -> int:
    service = _full_service(args.service)
    type_name, text = _split_call_arguments(args)
    request = parse_request(text)
    with RosSession("service", args.domain_id) as session:
        message, response = call_service(session, service, type_name, request, args.timeout)
    print("request:")
    print(_indent(format_message(message) if message_to_dict(message) else "{}"))
    print("response:")
    print(_indent(format_message(response) if message_to_dict(response) else "{}"))
    return 0


def _indent(text: str) -> str:
    return "\n".join("  " + line for line in text.splitlines())


def add_parser(subparsers) -> None:
    """The ``service`` command (list, type, call) on ``subparsers``."""
    parser = subparsers.add_parser(
        "service", help="list services, show their types, call one (like ros2 service)",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    verbs = parser.add_subparsers(dest="verb", metavar="<verb>", required=True)

    p = verbs.add_parser("list", help="the services in the graph (or of one node)")
    p.add_argument("--node", help="only the services of this node, e.g. /arm_sim")
    p.add_argument("-t", "--show-types", action="store_true", help="print each service's type")
    p.add_argument("--include-hidden-services", action="store_true",
                   help="also services of hidden nodes and hidden services (a name part starting with _)")
    p.add_argument("--no-parameter-services", action="store_true",
                   help="leave out the parameter services every node has (list_parameters, ...)")
    add_ros_arguments(p, timeout=5.0, timeout_help="seconds to wait at most for discovery to settle "
                      f"(no change for {QUIET:g} s) and for the node (with --node)")
    p.set_defaults(func=_list)

    p = verbs.add_parser("type", help="the type of a service")
    p.add_argument("service", help="service name, e.g. /arm_sim/start")
    add_ros_arguments(p, timeout=5.0, timeout_help="seconds to wait for the service to appear")
    p.set_defaults(func=_type)

    p = verbs.add_parser(
        "call", help="send one request and print the response",
        description="call <service> [<type>] [<request>]: the type defaults to the one in the "
                    "graph; the request is a YAML mapping of its fields, e.g. \"{data: true}\" "
                    "(default: every field at its default)")
    p.add_argument("service", help="service name, e.g. /arm_sim/attach_payload")
    p.add_argument("rest", nargs="*", metavar="[type] [request]",
                   help="service type pkg/srv/Type (default: from the graph), then the request "
                        "as YAML")
    add_ros_arguments(p, timeout=5.0, timeout_help="seconds to wait for the service to appear "
                      "and for its response")
    p.set_defaults(func=_call)
