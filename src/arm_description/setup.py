"""ament_python package arm_description (built by colcon; executables go to lib/arm_description). Dependencies: package.xml."""
from glob import glob

from setuptools import find_packages, setup

PACKAGE = "arm_description"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
        ("share/" + PACKAGE + "/urdf", glob("urdf/*.urdf")),
    ],
    install_requires=['setuptools', 'numpy', 'pin'],
    zip_safe=True,
    license="Apache-2.0",
    entry_points={"console_scripts": []},
)
