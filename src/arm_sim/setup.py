"""ament_python package arm_sim (built by colcon; executables go to lib/arm_sim). Dependencies: package.xml."""
from setuptools import find_packages, setup

PACKAGE = "arm_sim"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
    ],
    install_requires=['setuptools', 'numpy', 'pybullet', 'PyYAML'],
    zip_safe=True,
    license="Apache-2.0",
    entry_points={"console_scripts": ["arm_sim = arm_sim.node:main"]},
)
