"""The identified-parameter file (YAML, written by the identification package).

Keys read here (any other key is ignored)::

    sensor:
      offset: [6 values]                  # N, N, N, N·m, N·m, N·m
      calibration_matrix: [36 values]     # row major, wrench = C . (reading - offset)
    links:
      link_2:                             # URDF link name (the pedestal base_ft_sensor may appear)
        mass: 17.4                        # kg
        com: [x, y, z]                    # m, in the link frame
        inertia: [ixx, ixy, ixz, iyy, iyz, izz]   # kg·m², about the COM, link-frame axes

Both sections are optional. Link overrides replace the URDF <inertial> of that link; Pinocchio merges
fixed links into their carrying body, and :meth:`ArmModel.set_link_inertia` applies the change there.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from arm_description.model import ArmModel
from ft_estimator.calibration import Calibration, _finite


@dataclass(frozen=True)
class LinkInertia:
    """One link's identified inertial parameters (the ``links.<name>`` entry of the file)."""

    mass: float  # kg
    com: np.ndarray  # (3,) m, link frame
    inertia: np.ndarray  # (6,) ixx, ixy, ixz, iyy, iyz, izz, kg·m² about the COM


@dataclass(frozen=True)
class IdentifiedParameters:
    """A parsed parameter file: the sensor calibration (None if the file has no ``sensor`` section)
    and the links whose URDF inertial parameters it replaces; ``source`` names the file in errors."""

    calibration: Calibration | None = None
    links: dict[str, LinkInertia] = field(default_factory=dict)
    source: str = "<none>"

    def apply(self, model: ArmModel) -> None:
        """Replace the URDF inertial parameters of the listed links in ``model``."""
        for name, link in self.links.items():
            try:
                model.set_link_inertia(name, link.mass, link.com, link.inertia)
            except ValueError as err:
                raise ValueError(f"{self.source}: links.{name}: {err}") from None


def parse_parameters(doc: dict, source: str = "<dict>") -> IdentifiedParameters:
    """The parameters of a loaded YAML document (the layout of the module docstring); ValueError
    naming ``source`` and the field when a value is missing, not a number or out of range."""
    if doc is None:
        doc = {}
    if not isinstance(doc, dict):
        raise ValueError(f"{source}: expected a mapping at the top level, got {type(doc).__name__}")
    calibration = None
    sensor = doc.get("sensor")
    if sensor is not None:
        if not isinstance(sensor, dict):
            raise ValueError(f"{source}: 'sensor' must be a mapping")
        try:
            calibration = Calibration(offset=sensor.get("offset", [0.0] * 6),
                                      matrix=sensor.get("calibration_matrix", list(np.eye(6).ravel())))
        except ValueError as err:
            raise ValueError(f"{source}: {err}") from None
    links = {}
    raw_links = doc.get("links") or {}
    if not isinstance(raw_links, dict):
        raise ValueError(f"{source}: 'links' must be a mapping of link name to mass, com, inertia")
    for name, entry in raw_links.items():
        if not isinstance(entry, dict):
            raise ValueError(f"{source}: links.{name} must be a mapping with mass, com, inertia")
        missing = [k for k in ("mass", "com", "inertia") if k not in entry]
        if missing:
            raise ValueError(f"{source}: links.{name} lacks {missing}")
        try:
            mass = float(_finite([entry["mass"]], 1, f"links.{name}.mass")[0])
            com = _finite(entry["com"], 3, f"links.{name}.com")
            inertia = _finite(entry["inertia"], 6, f"links.{name}.inertia")
        except ValueError as err:
            raise ValueError(f"{source}: {err}") from None
        if mass < 0:
            raise ValueError(f"{source}: links.{name}.mass must be >= 0 kg, got {mass}")
        links[str(name)] = LinkInertia(mass, com, inertia)
    return IdentifiedParameters(calibration, links, source)


def load_parameters(path: str | Path) -> IdentifiedParameters:
    """The parameter file at ``path`` (FileNotFoundError if absent, ValueError if not valid YAML or
    not in the layout of the module docstring)."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"parameter file not found: {path}")
    from basesense_io.yamldoc import load_yaml

    return parse_parameters(load_yaml(path, "parameter file"), str(path))
