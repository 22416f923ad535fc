"""ament_python package identification (built by colcon; executables go to lib/identification). Dependencies: package.xml."""
from setuptools import find_packages, setup

PACKAGE = "identification"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
    ],
    install_requires=['setuptools', 'numpy', 'scipy', 'PyYAML', 'rosbags', 'matplotlib', 'pin', 'cvxpy'],
    zip_safe=True,
    license="Apache-2.0",
    entry_points={"console_scripts": ["identification = identification.node:main",
                                        "payload_estimator = identification.payload_node:main"]},
)
