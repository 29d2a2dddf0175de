from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(
    packages=["factory_planning", "factory_planning.bench", "factory_planning.commands",
              "factory_planning.ros"],
    package_dir={"": "src"}))
