"""URDF files: UTF-8 text, well-formed XML with a ``<robot>`` root; errors with line and column."""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from basesense_io.errors import InputError
from basesense_io.text import read_text


def parse_urdf(text: str, source: str | Path) -> ET.Element:
    """The root ``<robot>`` element of the URDF ``text`` (from ``source``)."""
    try:
        root = ET.fromstring(text)
    except ET.ParseError as err:
        line, column = err.position
        reason = str(err).split(":")[0]
        raise InputError(source, f"line {line}, column {column + 1}",
                         f"not well-formed XML ({reason}), expected a URDF") from None
    if root.tag != "robot":
        raise InputError(source, "root element", f"<{root.tag}>, expected a URDF's <robot>")
    return root


def read_urdf(path: str | Path) -> tuple[str, ET.Element]:
    """The text and the root element of the URDF file ``path``."""
    text = read_text(path, "URDF file")
    return text, parse_urdf(text, path)
