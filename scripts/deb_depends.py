#!/usr/bin/python3
"""Debian package relations of the synil .deb, from package.xml's run dependencies.

Each run dependency of package.xml (<depend>, <exec_depend>) is mapped through the table below
to the Debian bookworm package it needs at run time. A ROS package maps to the Debian package
that ships its manifest (/usr/share/<name>/package.xml): rospack and pluginlib resolve synil's
dependencies by manifest, so the library alone is not enough. A system library maps to SHLIBS:
dpkg-shlibdeps (CPack) derives the exact runtime library package from the binaries instead.
Packages that only launch files name (pkg="..."), and that are not run dependencies, become
Recommends: rviz and the robot model publisher for the demo's view, which a headless robot PC
can leave out with --no-install-recommends.

usage: deb_depends.py [--check] [--field depends|recommends] [PACKAGE_XML [LAUNCH_DIR]]
  prints the comma-separated field; --check also verifies on this machine that every mapped
  package is known to apt and that each ROS mapping ships that ROS package's manifest.
"""
import argparse
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

SHLIBS = "SHLIBS"  # a shared library: dpkg-shlibdeps names the package
HEADERS_ONLY = "HEADERS"  # compiled in, nothing at run time

# run dependency (package.xml) -> Debian package
DEBIAN = {
    "roscpp": "libroscpp-dev",
    "roslib": "libroslib-dev",
    "rosgraph_msgs": "libros-rosgraph-msgs-dev",
    "topic_tools": "libtopic-tools-dev",
    "rospy": "python3-rospy",
    "rosbag": "python3-rosbag",
    "rosbag_storage": "librosbag-storage4d",
    "roscpp_serialization": "libroscpp-core-dev",
    "rostime": "libroscpp-core-dev",
    "cpp_common": "libroscpp-core-dev",
    "std_msgs": "libstd-msgs-dev",
    "sensor_msgs": "libsensor-msgs-dev",
    "geometry_msgs": "libgeometry-msgs-dev",
    "visualization_msgs": "libvisualization-msgs-dev",
    "diagnostic_msgs": "libdiagnostic-msgs-dev",
    "diagnostic_updater": "libdiagnostic-updater-dev",
    "tf2": "libtf2-dev",
    "tf2_msgs": "libtf2-msgs-dev",
    "nodelet": "libnodeletlib-tools",
    "pluginlib": "pluginlib-dev",
    "message_runtime": "ros-message-runtime",
    "roslaunch": "python3-roslaunch",
    "rosbash": "rosbash",
    "robot_state_publisher": "ros-robot-state-publisher",
    "rviz": "rviz",
    "eigen": HEADERS_ONLY,
    "yaml-cpp": SHLIBS,
    "hdf5": SHLIBS,
    "libtorch-dev": SHLIBS,
    "libmujoco-dev": SHLIBS,
    "python3-matplotlib": "python3-matplotlib",
    "python3-numpy": "python3-numpy",  # the Python binding (import synil)
    "nodejs": "nodejs",  # the LeRobot reader's converter (scripts/lerobot/, docs/lerobot.md)
}
# Python modules synil's own scripts import (the .py nodes and plots), which package.xml's
# rosdep keys above do not pull in by themselves.
PYTHON_RUNTIME = ["python3", "python3-numpy", "python3-std-msgs", "python3-sensor-msgs",
                  "python3-geometry-msgs", "python3-diagnostic-msgs"]


def run_dependencies(package_xml):
    root = ET.parse(package_xml).getroot()
    names = [e.text.strip() for e in root if e.tag in ("depend", "exec_depend") and e.text]
    return list(dict.fromkeys(names))


def launch_packages(launch_dir):
    names = set()
    for name in sorted(os.listdir(launch_dir)):
        if name.endswith(".launch"):
            with open(os.path.join(launch_dir, name)) as f:
                names.update(re.findall(r'\bpkg="([^"$]+)"', f.read()))
    names.discard("synil")
    return sorted(names)


def mapped(keys, where):
    out = []
    for key in keys:
        if key not in DEBIAN:
            sys.exit(f"error: {where}: '{key}' has no Debian package in scripts/deb_depends.py")
        if DEBIAN[key] not in (SHLIBS, HEADERS_ONLY) and DEBIAN[key] not in out:
            out.append(DEBIAN[key])
    return out


def known_to_apt(debs):
    """The subset of debs that apt does not know (one apt-cache call for all of them)."""
    out = subprocess.run(["apt-cache", "show", "--no-all-versions"] + sorted(set(debs)),
                         capture_output=True, text=True).stdout
    known = set(re.findall(r"^Package: (\S+)", out, re.M))
    return sorted(set(debs) - known)


def check(keys, where):
    mapped(keys, where)  # an unmapped dependency is a named error before anything else
    ros = {k: DEBIAN[k] for k in keys if DEBIAN[k] not in (SHLIBS, HEADERS_ONLY)}
    bad = 0
    for deb in known_to_apt(list(ros.values()) + PYTHON_RUNTIME):
        print(f"error: apt knows no package {deb} (scripts/deb_depends.py)", file=sys.stderr)
        bad += 1
    manifests = {f"/usr/share/{k}/package.xml": k for k in ros
                 if os.path.exists(f"/usr/share/{k}/package.xml")}
    owners = subprocess.run(["dpkg", "-S"] + sorted(manifests), capture_output=True,
                            text=True).stdout
    for line in owners.splitlines():
        debs, path = line.split(": ", 1)
        key = manifests[path]
        if ros[key] not in [d.split(":")[0] for d in debs.split(", ")]:
            print(f"error: {key} -> {ros[key]}, but {path} belongs to {debs}", file=sys.stderr)
            bad += 1
    return bad


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("package_xml", nargs="?", default=os.path.join(here, "..", "package.xml"))
    parser.add_argument("launch_dir", nargs="?", default=os.path.join(here, "..", "launch"))
    parser.add_argument("--field", choices=["depends", "recommends"], default="depends")
    parser.add_argument("--check", action="store_true")
    args = parser.parse_args()
    run = run_dependencies(args.package_xml)
    launch_only = [k for k in launch_packages(args.launch_dir) if k not in run]
    if args.check:
        bad = check(run + launch_only, args.package_xml)
        if bad:
            sys.exit(1)
    if args.field == "depends":
        depends = mapped(run, args.package_xml)
        print(", ".join(depends + [d for d in PYTHON_RUNTIME if d not in depends]))
    else:
        print(", ".join(mapped(launch_only, args.launch_dir)))


if __name__ == "__main__":
    main()
