"""ament_python package fault_injection (built by colcon; executables go to lib/fault_injection). Dependencies: package.xml."""
from setuptools import find_packages, setup

PACKAGE = "fault_injection"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
    ],
    install_requires=['setuptools', 'numpy', 'PyYAML'],
    zip_safe=True,
    license="Apache-2.0",
    entry_points={"console_scripts": ["fault_injector = fault_injection.node:main"]},
)
