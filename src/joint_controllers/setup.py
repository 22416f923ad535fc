"""ament_python package joint_controllers (built by colcon; executables go to lib/joint_controllers). Dependencies: package.xml."""
from setuptools import find_packages, setup

PACKAGE = "joint_controllers"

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
    entry_points={"console_scripts": ["joint_controller = joint_controllers.node:main"]},
)
