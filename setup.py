# The pure-Python part of the `synil` package (python/synil); catkin_python_setup() installs it
# and cmake/python_binding.cmake puts the compiled _synil extension beside it.
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=["synil"], package_dir={"": "python"}))
