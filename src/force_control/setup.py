"""ament_python package force_control (built by colcon; executables go to lib/force_control). Dependencies: package.xml."""
from setuptools import find_packages, setup

PACKAGE = "force_control"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
    ],
    install_requires=['setuptools', 'numpy'],
    zip_safe=True,
    license="Apache-2.0",
    entry_points={"console_scripts": ["force_controller = force_control.node:main"]},
)
