#!/usr/bin/env python3
# Copyright (c) the ocelot authors. License: see the project's LICENSE (BSD-3-Clause).
"""Generate robots/lynx/model.urdf, the ocelot "lynx" humanoid.

lynx is an original, deliberately simple humanoid designed for ocelot: about
1 m tall, 30 kg, 23 revolute joints, every body made of boxes, cylinders and
spheres. This script is the single source of truth for its numbers: every
inertia is computed here from the shapes and masses with the standard
formulas (compound bodies use the parallel-axis theorem), so visual geometry,
collision geometry and inertial data can never disagree.

Usage:
  python3 generate_model.py            # writes model.urdf next to this script
  python3 generate_model.py -o FILE    # writes FILE ("-" for stdout)
  python3 generate_model.py --summary  # also prints masses, heights, CoM

Only the Python standard library is used.

Conventions (see README.md): all frames are parallel to the root frame in the
zero pose (x forward, y left, z up); joint axes are unit vectors along the
coordinate axes; the left and right sides are mirror images with joint signs
chosen so that the same joint value means the same motion on both sides.
"""

import argparse
import math
import os
import sys

# ----------------------------------------------------------------------------
# Dimensions [m]. Heights are in the zero pose, measured from the soles.
# ----------------------------------------------------------------------------
FOOT_LENGTH = 0.16  # x
FOOT_WIDTH = 0.08  # y
FOOT_HEIGHT = 0.04  # z (box thickness)
ANKLE_HEIGHT = 0.06  # ankle axes above the sole
FOOT_FORWARD = 0.01  # sole centre ahead of the ankle axes
SHANK_LENGTH = 0.20  # knee to ankle
THIGH_LENGTH = 0.21  # hip to knee
HIP_BELOW_ROOT = 0.06  # hip axes below the root (pelvis) origin
HIP_HALF_SPACING = 0.07  # hip axes at y = +-0.07 -> feet 0.14 m apart

PELVIS_SIZE = (0.12, 0.20, 0.10)  # box centred on the root origin
WAIST_ABOVE_ROOT = 0.07  # torso axes above the root origin
CHEST_SIZE = (0.14, 0.22, 0.22)  # box
CHEST_BOTTOM = 0.02  # chest box bottom above the waist axes
NECK_ABOVE_WAIST = CHEST_BOTTOM + CHEST_SIZE[2]  # neck_2 frame: top of the chest
NECK_LENGTH = 0.03
NECK_RADIUS = 0.025
HEAD_RADIUS = 0.065

SHOULDER_ABOVE_WAIST = 0.20
SHOULDER_HALF_SPACING = 0.15  # arm axis 4 cm outside the chest side faces
UPPER_ARM_LENGTH = 0.17  # shoulder to elbow
UPPER_ARM_RADIUS = 0.03
FOREARM_LENGTH = 0.15  # elbow to wrist
FOREARM_RADIUS = 0.025
HAND_RADIUS = 0.035

THIGH_RADIUS = 0.04
SHANK_RADIUS = 0.035

# Small "actuator" bodies between co-located joints: (radius, length).
HIP_ACT = (0.035, 0.05)
ANKLE_ACT = (0.025, 0.05)
SHOULDER_ACT = (0.03, 0.05)
WAIST_ACT = (0.04, 0.06)

# ----------------------------------------------------------------------------
# Masses [kg]: 30 kg in total.
# ----------------------------------------------------------------------------
MASS = {
    "root_link": 4.0,
    "torso_1": 0.3,
    "torso_2": 0.3,
    "chest": 8.4,
    "head/neck": 0.3,
    "head/skull": 1.7,
    "shoulder_1": 0.15,
    "shoulder_2": 0.15,
    "upper_arm": 1.1,
    "forearm": 0.75,
    "hand": 0.35,
    "hip_1": 0.25,
    "hip_2": 0.25,
    "thigh": 2.2,
    "shank": 1.4,
    "ankle_1": 0.15,
    "foot": 0.75,
}

# Joint limits: (lower, upper) [rad], effort [N m], velocity [rad/s].
LEG_EFFORT, LEG_VEL = 60.0, 6.0
TORSO_EFFORT, TORSO_VEL = 40.0, 4.0
ARM_EFFORT, ARM_VEL = 20.0, 6.0
LIMITS = {
    "torso_pitch": (-0.35, 1.0, TORSO_EFFORT, TORSO_VEL),
    "torso_roll": (-0.5, 0.5, TORSO_EFFORT, TORSO_VEL),
    "torso_yaw": (-0.9, 0.9, TORSO_EFFORT, TORSO_VEL),
    "shoulder_pitch": (-1.0, 2.9, ARM_EFFORT, ARM_VEL),
    "shoulder_roll": (0.0, 2.6, ARM_EFFORT, ARM_VEL),
    "shoulder_yaw": (-1.2, 1.2, ARM_EFFORT, ARM_VEL),
    "elbow": (0.0, 2.3, ARM_EFFORT, ARM_VEL),
    "hip_pitch": (-0.5, 1.9, LEG_EFFORT, LEG_VEL),
    "hip_roll": (-0.3, 0.9, LEG_EFFORT, LEG_VEL),
    "hip_yaw": (-0.8, 0.8, LEG_EFFORT, LEG_VEL),
    "knee": (-2.1, 0.0, LEG_EFFORT, LEG_VEL),
    "ankle_pitch": (-0.8, 0.8, LEG_EFFORT, LEG_VEL),
    "ankle_roll": (-0.4, 0.4, LEG_EFFORT, LEG_VEL),
}

# Suggested slightly bent standing posture for walking (README). No leg roll, so
# the soles are flat because hip_pitch + knee + ankle_pitch = 0.
WALKING_POSTURE = {
    "torso_pitch": 0.1,
    "torso_roll": 0.0,
    "torso_yaw": 0.0,
    "shoulder_pitch": 0.0,
    "shoulder_roll": 0.2,
    "shoulder_yaw": 0.0,
    "elbow": 0.5,
    "hip_pitch": 0.3,
    "hip_roll": 0.0,
    "hip_yaw": 0.0,
    "knee": -0.6,
    "ankle_pitch": 0.3,
    "ankle_roll": 0.0,
}

# The 23 controlled joints in the planner's order.
JOINT_ORDER = [
    "torso_pitch", "torso_roll", "torso_yaw",
    "l_shoulder_pitch", "l_shoulder_roll", "l_shoulder_yaw", "l_elbow",
    "r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw", "r_elbow",
    "l_hip_pitch", "l_hip_roll", "l_hip_yaw", "l_knee", "l_ankle_pitch", "l_ankle_roll",
    "r_hip_pitch", "r_hip_roll", "r_hip_yaw", "r_knee", "r_ankle_pitch", "r_ankle_roll",
]  # yapf: disable

AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}
# URDF cylinders lie along their local z; these rpy put them along x, y or z.
CYL_RPY = {"x": (0.0, math.pi / 2, 0.0), "y": (math.pi / 2, 0.0, 0.0), "z": (0.0, 0.0, 0.0)}

MATERIALS = {
    "dark": (0.25, 0.27, 0.30, 1.0),
    "light": (0.80, 0.80, 0.78, 1.0),
    "accent": (0.90, 0.55, 0.15, 1.0),
}


# ----------------------------------------------------------------------------
# Shapes and inertias
# ----------------------------------------------------------------------------
def box(size, xyz, mass, material):
    a, b, c = size
    inertia = (mass * (b * b + c * c) / 12.0, mass * (a * a + c * c) / 12.0,
               mass * (a * a + b * b) / 12.0)
    return {"kind": "box", "size": size, "xyz": xyz, "rpy": (0.0, 0.0, 0.0), "mass": mass,
            "inertia": inertia, "material": material}


def cylinder(radius, length, axis, xyz, mass, material):
    axial = mass * radius * radius / 2.0
    transverse = mass * (3.0 * radius * radius + length * length) / 12.0
    inertia = tuple(axial if k == axis else transverse for k in "xyz")
    return {"kind": "cylinder", "radius": radius, "length": length, "xyz": xyz,
            "rpy": CYL_RPY[axis], "mass": mass, "inertia": inertia, "material": material}


def sphere(radius, xyz, mass, material):
    i = 2.0 * mass * radius * radius / 5.0
    return {"kind": "sphere", "radius": radius, "xyz": xyz, "rpy": (0.0, 0.0, 0.0),
            "mass": mass, "inertia": (i, i, i), "material": material}


def compound_inertial(parts):
    """Mass, centre of mass and 3x3 inertia about the CoM (link axes)."""
    m = sum(p["mass"] for p in parts)
    com = [sum(p["mass"] * p["xyz"][k] for p in parts) / m for k in range(3)]
    inertia = [[0.0] * 3 for _ in range(3)]
    for p in parts:
        d = [p["xyz"][k] - com[k] for k in range(3)]
        d2 = sum(x * x for x in d)
        for r in range(3):
            inertia[r][r] += p["inertia"][r]  # primitives are axis-aligned
            for c in range(3):
                inertia[r][c] += p["mass"] * ((d2 if r == c else 0.0) - d[r] * d[c])
    return m, com, inertia


# ----------------------------------------------------------------------------
# The robot
# ----------------------------------------------------------------------------
def build():
    """Returns (links, joints). links: name -> list of parts (empty: a frame).
    joints: list of dicts in tree order."""
    links = {}
    joints = []

    def joint(name, parent, child, xyz, axis=None, sign=1.0, limit_key=None):
        j = {"name": name, "parent": parent, "child": child, "xyz": xyz}
        if axis is None:
            j["type"] = "fixed"
        else:
            j["type"] = "revolute"
            j["axis"] = tuple(sign * v for v in AXES[axis])
            j["limit"] = LIMITS[limit_key]
            j["key"] = limit_key
        joints.append(j)

    # Pelvis and torso.
    links["root_link"] = [box(PELVIS_SIZE, (0.0, 0.0, 0.0), MASS["root_link"], "dark")]
    r, l = WAIST_ACT
    links["torso_1"] = [cylinder(r, l, "y", (0.0, 0.0, 0.0), MASS["torso_1"], "accent")]
    links["torso_2"] = [cylinder(r, l, "x", (0.0, 0.0, 0.0), MASS["torso_2"], "accent")]
    links["chest"] = [
        box(CHEST_SIZE, (0.0, 0.0, CHEST_BOTTOM + CHEST_SIZE[2] / 2.0), MASS["chest"], "dark")
    ]
    links["neck_2"] = []
    head_centre = NECK_LENGTH + HEAD_RADIUS  # above neck_2
    links["head"] = [
        cylinder(NECK_RADIUS, NECK_LENGTH, "z", (0.0, 0.0, NECK_LENGTH / 2.0 - head_centre),
                 MASS["head/neck"], "accent"),
        sphere(HEAD_RADIUS, (0.0, 0.0, 0.0), MASS["head/skull"], "light"),
    ]
    joint("torso_pitch", "root_link", "torso_1", (0.0, 0.0, WAIST_ABOVE_ROOT), "y", 1.0,
          "torso_pitch")
    joint("torso_roll", "torso_1", "torso_2", (0.0, 0.0, 0.0), "x", 1.0, "torso_roll")
    joint("torso_yaw", "torso_2", "chest", (0.0, 0.0, 0.0), "z", 1.0, "torso_yaw")
    joint("neck_2_fixed_joint", "chest", "neck_2", (0.0, 0.0, NECK_ABOVE_WAIST))
    joint("head_fixed_joint", "neck_2", "head", (0.0, 0.0, head_centre))

    for side, s in (("l", 1.0), ("r", -1.0)):
        # Mirror rule: pitch axes are shared, roll and yaw axes flip sign, so a
        # joint value means the same (mirrored) motion on both sides.
        def n(x):
            return side + "_" + x

        # Arm.
        r, l = SHOULDER_ACT
        links[n("shoulder_1")] = [
            cylinder(r, l, "y", (0.0, 0.0, 0.0), MASS["shoulder_1"], "accent")
        ]
        links[n("shoulder_2")] = [
            cylinder(r, l, "x", (0.0, 0.0, 0.0), MASS["shoulder_2"], "accent")
        ]
        links[n("upper_arm")] = [
            cylinder(UPPER_ARM_RADIUS, UPPER_ARM_LENGTH, "z", (0.0, 0.0, -UPPER_ARM_LENGTH / 2.0),
                     MASS["upper_arm"], "light")
        ]
        links[n("forearm")] = [
            cylinder(FOREARM_RADIUS, FOREARM_LENGTH, "z", (0.0, 0.0, -FOREARM_LENGTH / 2.0),
                     MASS["forearm"], "light")
        ]
        links[n("hand")] = [sphere(HAND_RADIUS, (0.0, 0.0, -HAND_RADIUS), MASS["hand"], "dark")]
        joint(n("shoulder_pitch"), "chest", n("shoulder_1"),
              (0.0, s * SHOULDER_HALF_SPACING, SHOULDER_ABOVE_WAIST), "y", -1.0, "shoulder_pitch")
        joint(n("shoulder_roll"), n("shoulder_1"), n("shoulder_2"), (0.0, 0.0, 0.0), "x", s,
              "shoulder_roll")
        joint(n("shoulder_yaw"), n("shoulder_2"), n("upper_arm"), (0.0, 0.0, 0.0), "z", s,
              "shoulder_yaw")
        joint(n("elbow"), n("upper_arm"), n("forearm"), (0.0, 0.0, -UPPER_ARM_LENGTH), "y", -1.0,
              "elbow")
        joint(n("hand_fixed_joint"), n("forearm"), n("hand"), (0.0, 0.0, -FOREARM_LENGTH))

        # Leg.
        r, l = HIP_ACT
        links[n("hip_1")] = [cylinder(r, l, "y", (0.0, 0.0, 0.0), MASS["hip_1"], "accent")]
        links[n("hip_2")] = [cylinder(r, l, "x", (0.0, 0.0, 0.0), MASS["hip_2"], "accent")]
        links[n("thigh")] = [
            cylinder(THIGH_RADIUS, THIGH_LENGTH, "z", (0.0, 0.0, -THIGH_LENGTH / 2.0),
                     MASS["thigh"], "light")
        ]
        links[n("shank")] = [
            cylinder(SHANK_RADIUS, SHANK_LENGTH, "z", (0.0, 0.0, -SHANK_LENGTH / 2.0),
                     MASS["shank"], "light")
        ]
        r, l = ANKLE_ACT
        links[n("ankle_1")] = [cylinder(r, l, "x", (0.0, 0.0, 0.0), MASS["ankle_1"], "accent")]
        links[n("foot")] = [
            box((FOOT_LENGTH, FOOT_WIDTH, FOOT_HEIGHT),
                (FOOT_FORWARD, 0.0, FOOT_HEIGHT / 2.0 - ANKLE_HEIGHT), MASS["foot"], "dark")
        ]
        links[n("sole")] = []
        joint(n("hip_pitch"), "root_link", n("hip_1"), (0.0, s * HIP_HALF_SPACING, -HIP_BELOW_ROOT),
              "y", -1.0, "hip_pitch")
        joint(n("hip_roll"), n("hip_1"), n("hip_2"), (0.0, 0.0, 0.0), "x", s, "hip_roll")
        joint(n("hip_yaw"), n("hip_2"), n("thigh"), (0.0, 0.0, 0.0), "z", s, "hip_yaw")
        joint(n("knee"), n("thigh"), n("shank"), (0.0, 0.0, -THIGH_LENGTH), "y", -1.0, "knee")
        joint(n("ankle_pitch"), n("shank"), n("ankle_1"), (0.0, 0.0, -SHANK_LENGTH), "y", -1.0,
              "ankle_pitch")
        joint(n("ankle_roll"), n("ankle_1"), n("foot"), (0.0, 0.0, 0.0), "x", s, "ankle_roll")
        joint(n("sole_fixed_joint"), n("foot"), n("sole"), (FOOT_FORWARD, 0.0, -ANKLE_HEIGHT))

    revolute = [j["name"] for j in joints if j["type"] == "revolute"]
    assert sorted(revolute) == sorted(JOINT_ORDER), revolute
    return links, joints


# ----------------------------------------------------------------------------
# URDF writer
# ----------------------------------------------------------------------------
def fmt(v):
    if abs(v) < 1e-15:
        return "0"
    return "%.10g" % v


def vec(v):
    return " ".join(fmt(x) for x in v)


def rpy_vec(v):
    return " ".join("0" if x == 0.0 else repr(x) for x in v)


def geometry_xml(p):
    if p["kind"] == "box":
        return '<box size="%s"/>' % vec(p["size"])
    if p["kind"] == "cylinder":
        return '<cylinder radius="%s" length="%s"/>' % (fmt(p["radius"]), fmt(p["length"]))
    return '<sphere radius="%s"/>' % fmt(p["radius"])


def to_urdf(links, joints):
    out = []
    w = out.append
    w('<?xml version="1.0"?>')
    w("<!-- lynx: an original humanoid model of the ocelot project.")
    w("     GENERATED by robots/lynx/generate_model.py; do not edit by hand.")
    w("     License: see the project's LICENSE (BSD-3-Clause). -->")
    w('<robot name="lynx">')
    for name, rgba in MATERIALS.items():
        w('  <material name="%s"><color rgba="%s"/></material>' % (name, vec(rgba)))
    for name, parts in links.items():
        if not parts:
            w('  <link name="%s"/>' % name)
            continue
        m, com, inertia = compound_inertial(parts)
        w('  <link name="%s">' % name)
        w("    <inertial>")
        w('      <origin xyz="%s" rpy="0 0 0"/>' % vec(com))
        w('      <mass value="%s"/>' % fmt(m))
        w('      <inertia ixx="%s" ixy="%s" ixz="%s" iyy="%s" iyz="%s" izz="%s"/>' %
          (fmt(inertia[0][0]), fmt(inertia[0][1]), fmt(inertia[0][2]), fmt(inertia[1][1]),
           fmt(inertia[1][2]), fmt(inertia[2][2])))
        w("    </inertial>")
        for p in parts:
            for tag in ("visual", "collision"):
                w("    <%s>" % tag)
                w('      <origin xyz="%s" rpy="%s"/>' % (vec(p["xyz"]), rpy_vec(p["rpy"])))
                w("      <geometry>%s</geometry>" % geometry_xml(p))
                if tag == "visual":
                    w('      <material name="%s"/>' % p["material"])
                w("    </%s>" % tag)
        w("  </link>")
    for j in joints:
        w('  <joint name="%s" type="%s">' % (j["name"], j["type"]))
        w('    <parent link="%s"/>' % j["parent"])
        w('    <child link="%s"/>' % j["child"])
        w('    <origin xyz="%s" rpy="0 0 0"/>' % vec(j["xyz"]))
        if j["type"] == "revolute":
            lo, hi, effort, velocity = j["limit"]
            w('    <axis xyz="%s"/>' % vec(j["axis"]))
            w('    <limit lower="%s" upper="%s" effort="%s" velocity="%s"/>' %
              (fmt(lo), fmt(hi), fmt(effort), fmt(velocity)))
        w("  </joint>")
    w("</robot>")
    return "\n".join(out) + "\n"


# ----------------------------------------------------------------------------
# Summary: a tiny forward kinematics for the README numbers
# ----------------------------------------------------------------------------
def rot(axis, angle):
    x, y, z = axis
    c, s = math.cos(angle), math.sin(angle)
    t = 1.0 - c
    return [[t * x * x + c, t * x * y - s * z, t * x * z + s * y],
            [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
            [t * x * z - s * y, t * y * z + s * x, t * z * z + c]]


def matmul(a, b):
    return [[sum(a[r][k] * b[k][c] for k in range(3)) for c in range(3)] for r in range(3)]


def matvec(a, v):
    return [sum(a[r][k] * v[k] for k in range(3)) for r in range(3)]


def forward_kinematics(joints, q):
    """World poses (R, p) of all links with the root at the identity."""
    poses = {"root_link": ([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], [0.0, 0.0, 0.0])}
    for j in joints:
        R, p = poses[j["parent"]]
        pc = [a + b for a, b in zip(p, matvec(R, j["xyz"]))]
        Rc = R
        if j["type"] == "revolute":
            Rc = matmul(R, rot(j["axis"], q.get(j["name"], 0.0)))
        poses[j["child"]] = (Rc, pc)
    return poses


def summary(links, joints, stream):
    def group(name):
        base = name[2:] if name[:2] in ("l_", "r_") else name
        if base in ("hip_1", "hip_2", "thigh", "shank", "ankle_1", "foot", "sole"):
            return "legs"
        if base in ("shoulder_1", "shoulder_2", "upper_arm", "forearm", "hand"):
            return "arms"
        if name in ("head", "neck_2"):
            return "head"
        return "pelvis+torso"

    total = 0.0
    groups = {}
    w = stream.write
    w("Link masses [kg]:\n")
    for name, parts in links.items():
        if not parts:
            continue
        m, com, inertia = compound_inertial(parts)
        total += m
        groups[group(name)] = groups.get(group(name), 0.0) + m
        w("  %-16s %6.3f\n" % (name, m))
    w("Total mass: %.3f kg\n" % total)
    for g, m in groups.items():
        w("  %-13s %6.3f kg (%4.1f %%)\n" % (g, m, 100.0 * m / total))

    for label, posture in (("zero pose", {}), ("walking posture", WALKING_POSTURE)):
        q = {}
        for name in JOINT_ORDER:
            base = name[2:] if name[:2] in ("l_", "r_") else name
            q[name] = posture.get(base, 0.0)
        poses = forward_kinematics(joints, q)
        sole_z = poses["l_sole"][1][2]
        assert abs(sole_z - poses["r_sole"][1][2]) < 1e-12
        com = [0.0, 0.0, 0.0]
        top = -1e9
        for name, parts in links.items():
            R, p = poses[name]
            for part in parts:
                c = [a + b for a, b in zip(p, matvec(R, part["xyz"]))]
                for k in range(3):
                    com[k] += part["mass"] * c[k] / total
                if name == "head" and part["kind"] == "sphere":
                    top = max(top, c[2] + part["radius"])
        mid = [(a + b) / 2.0 for a, b in zip(poses["l_sole"][1], poses["r_sole"][1])]
        w("%s:\n" % label)
        w("  root above soles     %.4f m\n" % (-sole_z))
        w("  head top above soles %.4f m\n" % (top - sole_z))
        w("  CoM above soles      %.4f m\n" % (com[2] - sole_z))
        w("  CoM minus sole-centre midpoint (x, y) = (%.4f, %.4f) m\n" %
          (com[0] - mid[0], com[1] - mid[1]))
        w("  sole centres (root frame): l %s, r %s\n" %
          (vec([round(v, 4) for v in poses["l_sole"][1]]),
           vec([round(v, 4) for v in poses["r_sole"][1]])))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    here = os.path.dirname(os.path.abspath(__file__))
    parser.add_argument("-o", "--output", default=os.path.join(here, "model.urdf"))
    parser.add_argument("--summary", action="store_true")
    args = parser.parse_args()
    links, joints = build()
    text = to_urdf(links, joints)
    if args.output == "-":
        sys.stdout.write(text)
    else:
        with open(args.output, "w") as f:
            f.write(text)
    if args.summary:
        summary(links, joints, sys.stderr if args.output == "-" else sys.stdout)


if __name__ == "__main__":
    main()
