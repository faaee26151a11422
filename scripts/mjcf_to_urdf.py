#!/usr/bin/env python3
"""Writes a URDF (robot_description) for rviz from synil's MJCF arm, so that robot_state_publisher
can turn the bridge's joint_states into TF and rviz can draw the arm.

Handles the subset the arm uses: nested bodies with `pos` (and optional `quat`), at most one
hinge or slide joint per body (at the body origin), and capsule/cylinder/sphere/box geoms.
Free bodies (the can) and world geoms are skipped, except static world geoms (table, bins),
which are attached to the root link as visuals. Visual only: no inertia or collision.
"""
import argparse
import math
import sys
import xml.etree.ElementTree as ET

ROOT_LINK = "world"


def floats(text, default):
    return [float(v) for v in text.split()] if text else list(default)


def quat_to_rpy(w, x, y, z):
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


def z_to_direction_rpy(d):
    """rpy of a rotation taking +z to unit vector d."""
    x, y, z = d
    angle = math.acos(max(-1.0, min(1.0, z)))
    axis = (-y, x, 0.0)
    n = math.hypot(axis[0], axis[1])
    if n < 1e-12:
        return (0.0, 0.0, 0.0) if z > 0 else (math.pi, 0.0, 0.0)
    ax, ay = axis[0] / n, axis[1] / n
    s = math.sin(angle / 2)
    return quat_to_rpy(math.cos(angle / 2), ax * s, ay * s, 0.0)


class Converter:
    def __init__(self, root):
        self.root = root
        self.links, self.joints = [], []
        self.defaults = {}
        for d in root.iter("default"):
            cls = d.get("class", "main")
            geom = d.find("geom")
            if geom is not None:
                self.defaults[cls] = dict(geom.attrib)

    def geom_attrs(self, geom):
        attrs = dict(self.defaults.get("main", {}))
        if geom.get("class"):
            attrs.update(self.defaults.get(geom.get("class"), {}))
        attrs.update(geom.attrib)
        return attrs

    def visual(self, geom):
        a = self.geom_attrs(geom)
        kind = a.get("type", "sphere")
        size = floats(a.get("size"), [0.01])
        rpy = (0.0, 0.0, 0.0)
        if "fromto" in a:
            p = floats(a["fromto"], [0] * 6)
            start, end = p[:3], p[3:]
            d = [e - s for s, e in zip(start, end)]
            length = math.sqrt(sum(v * v for v in d))
            xyz = [(s + e) / 2 for s, e in zip(start, end)]
            rpy = z_to_direction_rpy([v / length for v in d]) if length > 0 else rpy
            shape = f'<cylinder radius="{size[0]}" length="{length}"/>'
        else:
            xyz = floats(a.get("pos"), [0, 0, 0])
            if "quat" in a:
                rpy = quat_to_rpy(*floats(a["quat"], [1, 0, 0, 0]))
            if kind == "sphere":
                shape = f'<sphere radius="{size[0]}"/>'
            elif kind == "box":
                shape = '<box size="{} {} {}"/>'.format(*(2 * s for s in size[:3]))
            elif kind in ("cylinder", "capsule"):
                shape = f'<cylinder radius="{size[0]}" length="{2 * size[1]}"/>'
            else:
                return None  # planes and meshes have no URDF visual here
        rgba = a.get("rgba", "0.7 0.7 0.7 1")
        return (f'    <visual><origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}" '
                f'rpy="{rpy[0]} {rpy[1]} {rpy[2]}"/><geometry>{shape}</geometry>'
                f'<material name="c{abs(hash(rgba)) % 100000}"><color rgba="{rgba}"/></material>'
                f'</visual>')

    def add_body(self, body, parent, offset=(0.0, 0.0, 0.0)):
        if body.find("freejoint") is not None or any(
                j.get("type") == "free" for j in body.findall("joint")):
            return
        name = body.get("name")
        pos = [p + o for p, o in zip(floats(body.get("pos"), [0, 0, 0]), offset)]
        rpy = quat_to_rpy(*floats(body.get("quat"), [1, 0, 0, 0]))
        joint = body.find("joint")
        visuals = [v for v in (self.visual(g) for g in body.findall("geom")) if v]
        self.links.append(f'  <link name="{name}">\n' + "\n".join(visuals) + "\n  </link>")
        origin = f'<origin xyz="{pos[0]} {pos[1]} {pos[2]}" rpy="{rpy[0]} {rpy[1]} {rpy[2]}"/>'
        if joint is None:
            self.joints.append(f'  <joint name="{name}_fixed" type="fixed"><parent link="{parent}"/>'
                               f'<child link="{name}"/>{origin}</joint>')
        else:
            kind = {"hinge": "revolute", "slide": "prismatic"}[joint.get("type", "hinge")]
            axis = joint.get("axis", "0 0 1")
            lo, hi = floats(joint.get("range"), [-math.pi, math.pi])
            self.joints.append(
                f'  <joint name="{joint.get("name")}" type="{kind}"><parent link="{parent}"/>'
                f'<child link="{name}"/>{origin}<axis xyz="{axis}"/>'
                f'<limit lower="{lo}" upper="{hi}" effort="100" velocity="10"/></joint>')
        for child in body.findall("body"):
            self.add_body(child, name)

    def convert(self, robot_name):
        world = self.root.find("worldbody")
        static = [v for v in (self.visual(g) for g in world.findall("geom")) if v]
        for b in world.findall("body"):  # bodies without joints that hold only geoms (bins)
            if b.find("joint") is None and b.find("freejoint") is None and b.find("body") is None:
                offset = floats(b.get("pos"), [0, 0, 0])
                for g in b.findall("geom"):
                    v = self.visual(g)
                    if v:
                        gp = floats(self.geom_attrs(g).get("pos"), [0, 0, 0])
                        static.append(v.replace(
                            '<origin xyz="{} {} {}"'.format(*gp),
                            '<origin xyz="{} {} {}"'.format(*(a + o for a, o in zip(gp, offset)))))
        self.links.append(f'  <link name="{ROOT_LINK}">\n' + "\n".join(static) + "\n  </link>")
        for b in world.findall("body"):
            if b.find("body") is not None or b.find("joint") is not None:
                self.add_body(b, ROOT_LINK)
        return (f'<?xml version="1.0"?>\n<!-- generated from MJCF by scripts/mjcf_to_urdf.py -->\n'
                f'<robot name="{robot_name}">\n' + "\n".join(self.links + self.joints) +
                "\n</robot>\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("mjcf")
    parser.add_argument("--output", help="default: standard output")
    args = parser.parse_args()
    try:
        root = ET.parse(args.mjcf).getroot()
    except (OSError, ET.ParseError) as error:
        sys.exit(f"error: {args.mjcf}: {error}")
    urdf = Converter(root).convert(root.get("model", "robot"))
    if args.output:
        with open(args.output, "w") as f:
            f.write(urdf)
    else:
        sys.stdout.write(urdf)


if __name__ == "__main__":
    main()
