"""ament_python package contact_sensing (built by colcon; executables go to lib/contact_sensing). Dependencies: package.xml."""
from setuptools import find_packages, setup

PACKAGE = "contact_sensing"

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
    entry_points={"console_scripts": ["contact_estimator = contact_sensing.node:main"]},
)
