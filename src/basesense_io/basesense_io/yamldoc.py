"""YAML documents: syntax errors with line and column, keys looked up with what was expected."""
from __future__ import annotations

from pathlib import Path

import yaml

from basesense_io.errors import InputError
from basesense_io.text import decode, read_bytes

_MISSING = object()


def parse_yaml(text: str, path: str | Path):
    """The YAML document ``text`` (from ``path``); InputError with the line and column of a syntax error."""
    try:
        return yaml.safe_load(text)
    except yaml.MarkedYAMLError as err:
        mark = err.problem_mark or err.context_mark
        place = f"line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        raise InputError(path, place, f"not valid YAML ({err.problem or err.context})") from None
    except yaml.YAMLError as err:
        raise InputError(path, "", f"not valid YAML ({err})") from None


def load_yaml(path: str | Path, what: str = "YAML file"):
    """The YAML document in the file ``path`` (text checks of :mod:`basesense_io.text`)."""
    return parse_yaml(decode(read_bytes(path, what), path, what), path)


def mapping(doc, path: str | Path, where: str = "", expected: str = "a mapping") -> dict:
    """``doc`` if it is a mapping, else InputError saying what it is."""
    if not isinstance(doc, dict):
        raise InputError(path, f"key '{where}'" if where else "top level",
                         f"expected {expected}, found {type(doc).__name__}")
    return doc


def key(doc, dotted: str, path: str | Path, expected: str = "", default=_MISSING):
    """``doc[a][b]...`` for ``dotted`` = 'a.b...'; InputError naming the first key that is absent
    (and the keys that are there), or ``default`` if one is given."""
    node, seen = doc, []
    for part in dotted.split("."):
        mapping(node, path, ".".join(seen), f"a mapping with key '{part}'")
        if part not in node:
            if default is not _MISSING:
                return default
            have = sorted(map(str, node)) or "none"
            raise InputError(path, f"key '{'.'.join(seen + [part])}'",
                             f"missing{': expected ' + expected if expected else ''}; the keys there are {have}")
        node = node[part]
        seen.append(part)
    return node


def numbers(value, path: str | Path, where: str, count: int):
    """``value`` as a list of ``count`` finite floats; InputError otherwise."""
    import math

    ok = isinstance(value, (list, tuple)) and len(value) == count and all(
        isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in value)
    if not ok:
        shown = repr(value) if len(repr(value)) < 80 else repr(value)[:77] + "..."
        raise InputError(path, f"key '{where}'", f"expected a list of {count} finite numbers, found {shown}")
    return [float(x) for x in value]
