"""Where the rig finds its configuration: the one config root of the checkout.

``config_root()`` is the folder that holds ``config/`` (robot, estimator and gains files) and
``runs/`` (experiment output): ``$BASESENSE_ROOT`` when set (``scripts/env.sh`` sets it), else the
source checkout this package was built from (a colcon ``--symlink-install`` resolves to it), else
the current folder.
"""
from __future__ import annotations

import os
from pathlib import Path


def config_root() -> Path:
    """The checkout whose ``config/`` and ``runs/`` the experiments, tuning and twins use."""
    env = os.environ.get("BASESENSE_ROOT")
    if env:
        return Path(env)
    source = Path(__file__).resolve().parents[3]
    if (source / "config").is_dir():
        return source
    return Path.cwd()


def config_file(*parts: str) -> Path:
    """``config_root() / "config" / parts...``; FileNotFoundError naming the path if it is missing."""
    path = config_root().joinpath("config", *parts)
    if not path.exists():
        raise FileNotFoundError(f"{path} not found (set BASESENSE_ROOT to the basesense checkout)")
    return path
