"""ament_python package basesense_io (built by colcon). Dependencies: package.xml."""
from setuptools import find_packages, setup

PACKAGE = "basesense_io"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
    ],
    install_requires=['setuptools', 'numpy', 'PyYAML', 'rosbags', 'mcap'],
    zip_safe=True,
    license="Apache-2.0",
    entry_points={"console_scripts": []},
)
