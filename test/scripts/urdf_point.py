#!/usr/bin/env python3
"""Forward kinematics of a URDF (no ROS needed): prints the world position of a point given in a
link's frame, for joint positions given by name. Used to check the generated robot_description
against MuJoCo's own kinematics."""
import argparse
import math
import xml.etree.ElementTree as ET

import numpy as np


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def axis_angle(axis, angle):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("urdf")
    parser.add_argument("--link", required=True)
    parser.add_argument("--point", nargs=3, type=float, default=[0, 0, 0])
    parser.add_argument("--joints", nargs="*", default=[], help="name=value ...")
    args = parser.parse_args()
    q = {k: float(v) for k, v in (j.split("=") for j in args.joints)}
    root = ET.parse(args.urdf).getroot()
    parent_of = {}
    for joint in root.findall("joint"):
        parent_of[joint.find("child").get("link")] = joint
    chain, link = [], args.link
    while link in parent_of:
        chain.append(parent_of[link])
        link = parent_of[link].find("parent").get("link")
    rotation, position = np.eye(3), np.zeros(3)
    for joint in reversed(chain):
        origin = joint.find("origin")
        xyz = [float(v) for v in origin.get("xyz", "0 0 0").split()]
        rpy = [float(v) for v in origin.get("rpy", "0 0 0").split()]
        position = position + rotation @ np.array(xyz)
        rotation = rotation @ rpy_matrix(*rpy)
        value = q.get(joint.get("name"), 0.0)
        axis = [float(v) for v in joint.find("axis").get("xyz").split()] if joint.find("axis") is not None else [0, 0, 1]
        if joint.get("type") == "revolute":
            rotation = rotation @ axis_angle(axis, value)
        elif joint.get("type") == "prismatic":
            position = position + rotation @ (np.array(axis) * value)
    point = position + rotation @ np.array(args.point)
    print(" ".join(repr(float(v)) for v in point))


if __name__ == "__main__":
    main()
