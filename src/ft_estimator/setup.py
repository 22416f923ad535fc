"""ament_python package ft_estimator (built by colcon; executables go to lib/ft_estimator). Dependencies: package.xml."""
from setuptools import find_packages, setup

PACKAGE = "ft_estimator"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
    ],
    install_requires=['setuptools', 'numpy', 'PyYAML', 'pin', 'scipy'],
    zip_safe=True,
    license="Apache-2.0",
    entry_points={"console_scripts": ["ft_estimator = ft_estimator.node:main"]},
)
