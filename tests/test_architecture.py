"""The architecture as contracts: layers and the product/rig split (import-linter, `.importlinter`), the
product importable without the simulator and the rig, and every package declaring what it imports."""
from __future__ import annotations

import ast
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src"
PACKAGES = sorted(p.name for p in SRC.iterdir() if (p / "package.xml").is_file())
RIG = ("arm_sim", "experiments", "basesense")
PRODUCT = [p for p in PACKAGES if p not in RIG]
#: import name -> PyPI distribution (setup.py install_requires) for the third-party modules we use
PYPI = {"numpy": "numpy", "scipy": "scipy", "yaml": "PyYAML", "pinocchio": "pin", "pybullet": "pybullet",
        "matplotlib": "matplotlib", "rosbags": "rosbags", "mcap": "mcap", "cvxpy": "cvxpy",
        "hypothesis": "hypothesis", "mcap_ros2": "mcap-ros2-support"}
#: ROS packages (package.xml exec_depend) we import
ROS = {"rclpy", "sensor_msgs", "geometry_msgs", "std_msgs", "std_srvs", "diagnostic_msgs", "rcl_interfaces",
       "rosgraph_msgs", "builtin_interfaces", "lifecycle_msgs", "ament_index_python", "rosidl_runtime_py"}


def test_import_contracts_hold():
    p = subprocess.run(["lint-imports", "--config", str(ROOT / ".importlinter")], capture_output=True, text=True,
                       cwd=ROOT, timeout=300)
    assert p.returncode == 0, p.stdout[-4000:] + p.stderr[-2000:]
    assert "broken" in p.stdout and ", 0 broken" in p.stdout


BLOCKER = """
import importlib.abc, sys
BLOCKED = {blocked!r}
class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in BLOCKED:
            raise ImportError(f"{{name}} is not importable in this test")
sys.meta_path.insert(0, Block())
import pkgutil, importlib
for pkg in {packages!r}:
    mod = importlib.import_module(pkg)
    for info in pkgutil.walk_packages(mod.__path__, pkg + "."):
        importlib.import_module(info.name)
print("imported", len(sys.modules))
"""


def test_every_product_module_imports_without_the_simulator_and_the_rig():
    code = BLOCKER.format(blocked=("arm_sim", "pybullet", "experiments", "basesense"), packages=PRODUCT)
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-4000:]


def _imports(package: str) -> set[str]:
    """Top-level names of the modules ``package``'s own modules import (any depth in the file)."""
    names = set()
    for path in (SRC / package / package).rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names.update(a.name.split(".")[0] for a in node.names)
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                names.add(node.module.split(".")[0])
    return names - {package}


def _setup_requires(package: str) -> set[str]:
    tree = ast.parse((SRC / package / "setup.py").read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.keyword) and node.arg == "install_requires":
            return {ast.literal_eval(e) for e in node.value.elts}
    return set()


@pytest.mark.parametrize("package", PACKAGES)
def test_package_declares_what_it_imports(package):
    imported = _imports(package)
    xml = ET.parse(SRC / package / "package.xml").getroot()
    depends = {e.text for e in xml.iter() if e.tag in ("exec_depend", "depend")}
    own = set(PACKAGES) & imported
    missing_ros = sorted((own | (ROS & imported)) - depends)
    assert not missing_ros, f"src/{package}/package.xml lacks <exec_depend> for {missing_ros}"
    requires = _setup_requires(package)
    missing_pypi = sorted(PYPI[m] for m in imported if m in PYPI and PYPI[m] not in requires)
    assert not missing_pypi, f"src/{package}/setup.py install_requires lacks {missing_pypi}"
    unknown = sorted(m for m in imported if m not in PYPI and m not in ROS and m not in PACKAGES
                     and m not in sys.stdlib_module_names)
    assert not unknown, f"{package} imports {unknown}: declare them (package.xml / setup.py) and list them here"
