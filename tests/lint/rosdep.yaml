# The rosdep keys of the workspace's package.xml files that are not ROS packages, resolved to
# Debian 12 packages. `make lint` builds a local rosdep database from this file (no download:
# the rosdep index cannot be fetched here), so catkin_lint checks every dependency: a key that
# is neither a catkin package nor listed here is reported as unknown. tests/scripts/lint also
# checks that each Debian package below is in the apt index and in apt-packages.txt.
# Add a key here when a package.xml gains a system dependency.
apriltag:
  debian: [libapriltag-dev]
gtest:
  debian: [libgtest-dev]
libfreenect:
  debian: [libfreenect-dev]
libopencv-dev:
  debian: [libopencv-dev]
libpcl-all-dev:
  debian: [libpcl-dev]
libusb-1.0-dev:
  debian: [libusb-1.0-0-dev]
pkg-config:
  debian: [pkg-config]
pybind11-dev:
  debian: [pybind11-dev]
python3-dev:
  debian: [python3-dev]
python3-matplotlib:
  debian: [python3-matplotlib]
python3-numpy:
  debian: [python3-numpy]
python3-opencv:
  debian: [python3-opencv]
python3-pil:
  debian: [python3-pil]
python3-pytest:
  debian: [python3-pytest]
python3-rospkg:
  debian: [python3-rospkg]
python3-scipy:
  debian: [python3-scipy]
python3-setuptools:
  debian: [python3-setuptools]
python3-yaml:
  debian: [python3-yaml]
yaml-cpp:
  debian: [libyaml-cpp-dev]
xvfb:
  debian: [xvfb]
