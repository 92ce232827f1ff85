#!/usr/bin/env python3
"""Generates Leo's robot model: leo.urdf, the meshes under meshes/, and README.md.

Leo is a tabletop robot after Leonardo (MIT Media Lab): about 0.8 m tall, standing on a
pedestal behind a table, with a 2-DOF torso, two 6-DOF arms ending in hands, a 4-DOF
neck, movable ears and an expressive face: 63 degrees of freedom.

Only the Python 3 standard library is used. Run it from anywhere:

    python3 configs/robots/leo/generate_leo.py

and commit what it writes. Edit this script, not its output.

Meshes are written in three formats so that every loader is exercised: binary STL,
COLLADA (torso.dae is Z_UP; head.dae is written Y_UP, and a loader that honours the up
axis must bring it back upright) and OBJ. Body meshes are convex-ish solids (stacked
rings), since the collision guard takes one convex hull per link mesh.
"""

import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
MESHES = os.path.join(HERE, "meshes")

# --------------------------------------------------------------------------- meshes


class Mesh:
    def __init__(self):
        self.vertices = []
        self.triangles = []

    def add(self, p):
        self.vertices.append(tuple(float(c) for c in p))
        return len(self.vertices) - 1

    def bounds(self):
        return ([min(v[i] for v in self.vertices) for i in range(3)],
                [max(v[i] for v in self.vertices) for i in range(3)])


def superellipse(rx, ry, n, power=2.0):
    """n points counter-clockwise (seen from +z) on |x/rx|^p + |y/ry|^p = 1."""
    points = []
    for k in range(n):
        t = 2 * math.pi * k / n
        c, s = math.cos(t), math.sin(t)
        x = rx * math.copysign(abs(c) ** (2.0 / power), c)
        y = ry * math.copysign(abs(s) ** (2.0 / power), s)
        points.append((x, y))
    return points


def ring_solid(rings, n=16, power=2.0, bottom=None, top=None):
    """A closed solid through horizontal rings, each (z, rx, ry[, cx, cy]), bottom to top.

    `bottom` and `top` are optional pole points (x, y, z); without them the end rings
    are capped flat. Triangles wind counter-clockwise seen from outside.
    """
    m = Mesh()
    ids = []
    for ring in rings:
        z, rx, ry = ring[0], ring[1], ring[2]
        cx = ring[3] if len(ring) > 3 else 0.0
        cy = ring[4] if len(ring) > 4 else 0.0
        ids.append([m.add((cx + x, cy + y, z)) for x, y in superellipse(rx, ry, n, power)])
    for i in range(len(ids) - 1):
        for j in range(n):
            a, b = ids[i][j], ids[i][(j + 1) % n]
            c, d = ids[i + 1][(j + 1) % n], ids[i + 1][j]
            m.triangles += [(a, b, c), (a, c, d)]
    first, last = rings[0], rings[-1]
    low = m.add(bottom if bottom else (first[3] if len(first) > 3 else 0.0, first[4] if len(first) > 4 else 0.0, first[0]))
    high = m.add(top if top else (last[3] if len(last) > 3 else 0.0, last[4] if len(last) > 4 else 0.0, last[0]))
    for j in range(n):
        m.triangles.append((low, ids[0][(j + 1) % n], ids[0][j]))
        m.triangles.append((high, ids[-1][j], ids[-1][(j + 1) % n]))
    return m


def ellipsoid(rx, ry, rz, center=(0.0, 0.0, 0.0), n=16, stacks=8):
    cx, cy, cz = center
    rings = []
    for i in range(1, stacks):
        phi = -math.pi / 2 + math.pi * i / stacks
        rings.append((cz + rz * math.sin(phi), rx * math.cos(phi), ry * math.cos(phi), cx, cy))
    return ring_solid(rings, n, bottom=(cx, cy, cz - rz), top=(cx, cy, cz + rz))


def capsule_down(radius, length, n=12):
    """A rounded rod from z=0 down to z=-length (unit of the finger visuals)."""
    r = radius
    rings = [(-length + r * (1 - math.cos(a)), r * math.sin(a), r * math.sin(a))
             for a in (math.pi / 6, math.pi / 3, math.pi / 2)]
    rings += [(-r * (1 - math.cos(a)), r * math.sin(a), r * math.sin(a))
              for a in (math.pi / 2, math.pi / 3, math.pi / 6)]
    return ring_solid(rings, n, bottom=(0, 0, -length), top=(0, 0, 0))


def transformed(mesh, f):
    out = Mesh()
    out.vertices = [f(v) for v in mesh.vertices]
    out.triangles = list(mesh.triangles)
    return out


def normal(a, b, c):
    u = [b[i] - a[i] for i in range(3)]
    w = [c[i] - a[i] for i in range(3)]
    n = (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])
    length = math.sqrt(sum(x * x for x in n)) or 1.0
    return tuple(x / length for x in n)


def write_stl(name, mesh):
    with open(os.path.join(MESHES, name), "wb") as f:
        f.write(("Leo " + name + " (generate_leo.py)").encode().ljust(80, b" "))
        f.write(struct.pack("<I", len(mesh.triangles)))
        for t in mesh.triangles:
            a, b, c = (mesh.vertices[i] for i in t)
            f.write(struct.pack("<12fH", *normal(a, b, c), *a, *b, *c, 0))


def write_obj(name, mesh):
    with open(os.path.join(MESHES, name), "w") as f:
        f.write("# Leo %s (generate_leo.py), metres, z up\no %s\n" % (name, name.split(".")[0]))
        for v in mesh.vertices:
            f.write("v %.6f %.6f %.6f\n" % v)
        for t in mesh.triangles:
            f.write("f %d %d %d\n" % tuple(i + 1 for i in t))


def write_dae(name, mesh, up_axis):
    """COLLADA 1.4.1. Coordinates are given in the file's own up-axis convention: for
    Y_UP, a point (x, y, z) of Leo's Z-up frame is written as (x, z, -y)."""
    if up_axis == "Z_UP":
        vertices = mesh.vertices
    elif up_axis == "Y_UP":
        vertices = [(x, z, -y) for x, y, z in mesh.vertices]
    else:
        raise ValueError(up_axis)
    geometry = name.split(".")[0]
    positions = " ".join("%.6f" % c for v in vertices for c in v)
    indices = " ".join(str(i) for t in mesh.triangles for i in t)
    with open(os.path.join(MESHES, name), "w") as f:
        f.write(f"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset>
    <contributor><authoring_tool>generate_leo.py</authoring_tool></contributor>
    <unit name="meter" meter="1"/>
    <up_axis>{up_axis}</up_axis>
  </asset>
  <library_geometries>
    <geometry id="{geometry}" name="{geometry}">
      <mesh>
        <source id="{geometry}-positions">
          <float_array id="{geometry}-positions-array" count="{3 * len(vertices)}">{positions}</float_array>
          <technique_common>
            <accessor source="#{geometry}-positions-array" count="{len(vertices)}" stride="3">
              <param name="X" type="float"/>
              <param name="Y" type="float"/>
              <param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="{geometry}-vertices">
          <input semantic="POSITION" source="#{geometry}-positions"/>
        </vertices>
        <triangles count="{len(mesh.triangles)}">
          <input semantic="VERTEX" source="#{geometry}-vertices" offset="0"/>
          <p>{indices}</p>
        </triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene" name="scene">
      <node id="{geometry}-node" name="{geometry}">
        <instance_geometry url="#{geometry}"/>
      </node>
    </visual_scene>
  </library_visual_scenes>
  <scene>
    <instance_visual_scene url="#scene"/>
  </scene>
</COLLADA>
""")


def make_meshes():
    """Every mesh, in its link's frame (metres, z up). Returns {file: Mesh}."""
    meshes = {}
    # Pedestal under the table-top plane: a rounded block, visual only (collision is a box).
    meshes["pedestal.stl"] = ring_solid(
        [(-0.30, 0.12, 0.13, -0.02), (-0.02, 0.12, 0.13, -0.02), (0.0, 0.11, 0.12, -0.02)], n=24, power=4)
    # Hips: a short rounded drum around the torso-yaw axis.
    meshes["hips.stl"] = ring_solid(
        [(-0.02, 0.085, 0.10), (0.02, 0.095, 0.11), (0.06, 0.09, 0.105), (0.08, 0.075, 0.09)], n=20, power=2.6)
    # Torso, in the torso frame (origin on the torso-pitch axis): belly to shoulders.
    meshes["torso.dae"] = ring_solid(
        [(0.00, 0.080, 0.095), (0.08, 0.090, 0.105), (0.18, 0.092, 0.112), (0.26, 0.085, 0.112),
         (0.31, 0.070, 0.100), (0.33, 0.052, 0.072), (0.34, 0.040, 0.055)], n=20, power=2.4)
    # Upper arm: from the shoulder centre down to the elbow (0.18 m), tapering.
    meshes["upper_arm.obj"] = ring_solid(
        [(-0.185, 0.026, 0.026), (-0.17, 0.030, 0.030), (-0.06, 0.034, 0.034), (-0.02, 0.033, 0.033)], n=14)
    # Forearm: elbow to wrist (0.16 m).
    meshes["forearm.obj"] = ring_solid(
        [(-0.16, 0.022, 0.020), (-0.14, 0.026, 0.024), (-0.03, 0.030, 0.028), (0.015, 0.026, 0.026)], n=14)
    # Palm: a rounded slab, thin along y (the palm faces the body's midline).
    meshes["hand.stl"] = ring_solid(
        [(-0.075, 0.026, 0.010), (-0.065, 0.032, 0.013), (-0.02, 0.033, 0.014), (-0.005, 0.024, 0.012)],
        n=16, power=3)
    # Finger visual: a unit rod (0.01 m thick, 1 m long); the URDF scales z by the length.
    meshes["finger.stl"] = transformed(capsule_down(0.25, 1.0), lambda v: (v[0] * 0.032, v[1] * 0.032, v[2]))
    # Neck: a column from the neck-pitch axis up toward the head joints (0.09 m up), clear of the head.
    meshes["neck.stl"] = ring_solid([(0.0, 0.038, 0.036), (0.04, 0.034, 0.032), (0.075, 0.030, 0.030)], n=16)
    # Head: an egg with a muzzle (written Y_UP), frame on the head-pitch axis.
    head = ellipsoid(0.085, 0.080, 0.075, center=(0.01, 0.0, 0.07), n=20, stacks=10)
    meshes["head.dae"] = head
    # Ear: a long flat leaf standing on its base (Leonardo's ears are big and expressive).
    meshes["ear.obj"] = ellipsoid(0.028, 0.008, 0.07, center=(0.0, 0.0, 0.075), n=14, stacks=8)
    # Eyelid: a thin spherical cap over the front-top of the eyeball (visual only).
    lid = Mesh()
    rings = []
    for i in range(5):
        polar = math.radians(10 + 20 * i)  # from the top down to 90 degrees
        row = []
        for k in range(9):
            az = math.radians(-80 + 20 * k)  # across the front
            r = 0.0165
            row.append(lid.add((r * math.sin(polar) * math.cos(az), r * math.sin(polar) * math.sin(az),
                                r * math.cos(polar))))
        rings.append(row)
    for i in range(4):
        for k in range(8):
            a, b, c, d = rings[i][k], rings[i][k + 1], rings[i + 1][k + 1], rings[i + 1][k]
            lid.triangles += [(a, c, b), (a, d, c)]
    meshes["eyelid.stl"] = lid
    # Brow tuft: a short rod along y.
    meshes["brow.stl"] = transformed(capsule_down(0.004, 0.022, n=8), lambda v: (v[0], v[2] + 0.011, v[1]))
    # Nose: a small rounded wedge (visual only).
    meshes["nose.obj"] = ellipsoid(0.012, 0.015, 0.01, center=(0.0, 0.0, 0.0), n=12, stacks=6)
    # Jaw: a wedge under the muzzle, from the jaw hinge forward; low at the back, so that
    # opening the mouth swings nothing into the neck.
    meshes["jaw.stl"] = transformed(
        ring_solid([(0.005, 0.012, 0.035, 0.012), (0.03, 0.025, 0.045, 0.03), (0.065, 0.022, 0.030, 0.045)],
                   n=14, power=2.2),
        lambda v: (v[2], v[1], -v[0] + 0.005))
    return meshes


# --------------------------------------------------------------------------- model

SIDES = (("right", -1.0), ("left", 1.0))


class Link:
    def __init__(self, name, visuals=(), collisions=(), inertial=None):
        self.name = name
        self.visuals = list(visuals)
        self.collisions = list(collisions)
        self.inertial = inertial


class Joint:
    def __init__(self, name, kind, parent, child, xyz=(0, 0, 0), rpy=(0, 0, 0), axis=None,
                 lower=None, upper=None, velocity=None, effort=None, mimic=None, doc=""):
        self.name, self.kind, self.parent, self.child = name, kind, parent, child
        self.xyz, self.rpy, self.axis = xyz, rpy, axis
        self.lower, self.upper, self.velocity, self.effort = lower, upper, velocity, effort
        self.mimic = mimic
        self.doc = doc


def mesh_geometry(file, xyz=(0, 0, 0), rpy=(0, 0, 0), scale=None, material=None):
    return {"kind": "mesh", "file": file, "xyz": xyz, "rpy": rpy, "scale": scale, "material": material}


def primitive(kind, xyz=(0, 0, 0), rpy=(0, 0, 0), material=None, **size):
    return {"kind": kind, "xyz": xyz, "rpy": rpy, "material": material, **size}


def box_inertial(mass, sx, sy, sz, xyz=(0, 0, 0)):
    return {"mass": mass, "xyz": xyz,
            "ixx": mass * (sy * sy + sz * sz) / 12, "iyy": mass * (sx * sx + sz * sz) / 12,
            "izz": mass * (sx * sx + sy * sy) / 12}


FUR, SKIN, EYE, PUPIL, DARK, PEDESTAL = "leo_fur", "leo_skin", "leo_eye", "leo_pupil", "leo_dark", "leo_pedestal"
MATERIALS = {FUR: (0.72, 0.56, 0.38, 1), SKIN: (0.91, 0.77, 0.64, 1), EYE: (0.95, 0.95, 0.92, 1),
             PUPIL: (0.15, 0.1, 0.05, 1), DARK: (0.25, 0.16, 0.12, 1), PEDESTAL: (0.35, 0.35, 0.38, 1)}


def build():
    links, joints = [], []

    def link(*args, **kw):
        links.append(Link(*args, **kw))
        return links[-1].name

    def joint(*args, **kw):
        joints.append(Joint(*args, **kw))

    # Base: on the table-top plane (z = 0), under the torso-yaw axis; the pedestal is below.
    link("base_link", visuals=[mesh_geometry("pedestal.stl", material=PEDESTAL)],
         collisions=[primitive("box", xyz=(-0.02, 0, -0.15), size=(0.24, 0.26, 0.30))])
    link("hips", visuals=[mesh_geometry("hips.stl", material=FUR)], collisions=[mesh_geometry("hips.stl")],
         inertial=box_inertial(1.5, 0.19, 0.22, 0.1, (0, 0, 0.03)))
    joint("torso_yaw", "revolute", "base_link", "hips", xyz=(0, 0, 0.02), axis=(0, 0, 1),
          lower=-0.8, upper=0.8, velocity=1.0, effort=40, doc="positive turns the body to its left")
    link("torso", visuals=[mesh_geometry("torso.dae", material=FUR)], collisions=[mesh_geometry("torso.dae")],
         inertial=box_inertial(3.0, 0.18, 0.22, 0.34, (0, 0, 0.16)))
    joint("torso_pitch", "revolute", "hips", "torso", xyz=(0, 0, 0.06), axis=(0, 1, 0),
          lower=-0.25, upper=0.5, velocity=0.8, effort=60, doc="positive leans forward, over the table")

    for side, s in SIDES:
        p = side + "_"
        # Shoulder: three axes through one point, 0.37 m above the table.
        link(p + "shoulder_pitch_link", inertial=box_inertial(0.05, 0.03, 0.03, 0.03))
        joint(p + "shoulder_pitch", "revolute", "torso", p + "shoulder_pitch_link", xyz=(0, s * 0.165, 0.29),
              axis=(0, -1, 0), lower=-0.8, upper=2.8, velocity=2.0, effort=8,
              doc="positive raises the arm forward")
        link(p + "shoulder_roll_link", visuals=[primitive("sphere", radius=0.04, material=FUR)],
             collisions=[primitive("sphere", radius=0.038)], inertial=box_inertial(0.2, 0.07, 0.07, 0.07))
        joint(p + "shoulder_roll", "revolute", p + "shoulder_pitch_link", p + "shoulder_roll_link",
              axis=(s, 0, 0), lower=-0.2, upper=1.7, velocity=2.0, effort=8,
              doc="positive lifts the arm sideways, away from the body")
        link(p + "upper_arm", visuals=[mesh_geometry("upper_arm.obj", material=FUR)],
             collisions=[mesh_geometry("upper_arm.obj")], inertial=box_inertial(0.4, 0.065, 0.065, 0.18, (0, 0, -0.09)))
        joint(p + "shoulder_yaw", "revolute", p + "shoulder_roll_link", p + "upper_arm",
              axis=(0, 0, -s), lower=-1.2, upper=1.4, velocity=2.5, effort=5,
              doc="positive turns the upper arm inward (a bent forearm swings toward the belly)")
        link(p + "forearm", visuals=[mesh_geometry("forearm.obj", material=FUR)],
             collisions=[mesh_geometry("forearm.obj")], inertial=box_inertial(0.3, 0.055, 0.05, 0.16, (0, 0, -0.08)))
        joint(p + "elbow", "revolute", p + "upper_arm", p + "forearm", xyz=(0, 0, -0.18), axis=(0, -1, 0),
              lower=0.0, upper=2.3, velocity=2.5, effort=5, doc="positive bends the elbow")
        link(p + "wrist", inertial=box_inertial(0.05, 0.03, 0.03, 0.03))
        joint(p + "wrist_roll", "revolute", p + "forearm", p + "wrist", xyz=(0, 0, -0.16), axis=(0, 0, -s),
              lower=-1.4, upper=1.4, velocity=3.0, effort=1.5,
              doc="positive turns the palm down (pronation) when the forearm points forward")
        link(p + "hand", visuals=[mesh_geometry("hand.stl", material=SKIN)], collisions=[mesh_geometry("hand.stl")],
             inertial=box_inertial(0.15, 0.065, 0.028, 0.07, (0, 0, -0.04)))
        joint(p + "wrist_pitch", "revolute", p + "wrist", p + "hand", axis=(-s, 0, 0),
              lower=-1.0, upper=1.2, velocity=3.0, effort=1.5, doc="positive bends the hand toward the palm")

        # Fingers hang from the end of the palm; the palm faces the midline, the thumb forward.
        flex_axis = (-s, 0, 0)  # toward the palm, like wrist_pitch

        def finger(name, length, x, parent=p + "hand", z=-0.072, **limits):
            link(p + name + "_finger",
                 visuals=[mesh_geometry("finger.stl", scale=(1, 1, length), material=SKIN)],
                 collisions=[primitive("cylinder", xyz=(0, 0, -length / 2), radius=0.008, length=length)])
            joint(p + name, "revolute", parent, p + name + "_finger", xyz=(x, 0, z), axis=flex_axis, **limits)

        link(p + "thumb_base", visuals=[primitive("sphere", radius=0.011, material=SKIN)])
        joint(p + "thumb_yaw", "revolute", p + "hand", p + "thumb_base", xyz=(0.036, s * -0.008, -0.025),
              axis=(0, 0, s), lower=0.0, upper=1.3, velocity=3.0, effort=0.5,
              doc="positive swings the thumb across the palm")
        link(p + "thumb", visuals=[mesh_geometry("finger.stl", scale=(1, 1, 0.04), material=SKIN)],
             collisions=[primitive("cylinder", xyz=(0, 0, -0.026), radius=0.009, length=0.028)])  # clear of the palm
        joint(p + "thumb_flex", "revolute", p + "thumb_base", p + "thumb", rpy=(0, -0.5, 0), axis=flex_axis,
              lower=0.0, upper=1.2, velocity=3.0, effort=0.5, doc="positive curls the thumb")
        finger("index", 0.03, 0.018, lower=0.0, upper=1.6, velocity=3.0, effort=0.5,
               doc="positive curls the index finger (its distal joint follows)")
        link(p + "index_finger_distal", visuals=[mesh_geometry("finger.stl", scale=(1, 1, 0.025), material=SKIN)],
             collisions=[primitive("cylinder", xyz=(0, 0, -0.0125), radius=0.0075, length=0.025)])
        joint(p + "index_distal", "revolute", p + "index_finger", p + "index_finger_distal", xyz=(0, 0, -0.03),
              axis=flex_axis, lower=0.0, upper=1.45, velocity=3.0, effort=0.5, mimic=(p + "index", 0.9, 0.0),
              doc="mimics %sindex x 0.9" % p)
        link(p + "fingertip")
        joint(p + "fingertip_joint", "fixed", p + "index_finger_distal", p + "fingertip", xyz=(0, 0, -0.025),
              doc="the end effector: the tip of the index finger")
        finger("middle", 0.05, 0.0, lower=0.0, upper=1.6, velocity=3.0, effort=0.5, doc="positive curls it")
        finger("ring", 0.045, -0.018, lower=0.0, upper=1.6, velocity=3.0, effort=0.5, doc="positive curls it")

    # Neck and head.
    link("neck_base", inertial=box_inertial(0.1, 0.05, 0.05, 0.02))
    joint("neck_yaw", "revolute", "torso", "neck_base", xyz=(0, 0, 0.35), axis=(0, 0, 1),
          lower=-1.4, upper=1.4, velocity=2.0, effort=4, doc="positive turns the head to its left")
    link("neck", visuals=[mesh_geometry("neck.stl", material=FUR)], collisions=[mesh_geometry("neck.stl")],
         inertial=box_inertial(0.2, 0.07, 0.07, 0.09, (0, 0, 0.045)))
    joint("neck_pitch", "revolute", "neck_base", "neck", axis=(0, 1, 0), lower=-0.4, upper=0.6, velocity=1.5,
          effort=6, doc="positive bends the neck forward")
    link("neck_roll_link", inertial=box_inertial(0.05, 0.03, 0.03, 0.03))
    joint("neck_roll", "revolute", "neck", "neck_roll_link", xyz=(0, 0, 0.09), axis=(1, 0, 0),
          lower=-0.4, upper=0.4, velocity=1.5, effort=3, doc="positive tilts the head toward its right shoulder")
    link("head", visuals=[mesh_geometry("head.dae", material=FUR)], collisions=[mesh_geometry("head.dae")],
         inertial=box_inertial(0.8, 0.17, 0.16, 0.15, (0.01, 0, 0.07)))
    joint("head_pitch", "revolute", "neck_roll_link", "head", axis=(0, 1, 0), lower=-0.5, upper=0.5, velocity=2.0,
          effort=3, doc="positive nods the head down")

    for side, s in SIDES:
        p = side + "_"
        # Ears: two axes at the top-back of the head; the ear leans out a little.
        link(p + "ear_pitch_link")
        joint(p + "ear_pitch", "revolute", "head", p + "ear_pitch_link", xyz=(-0.015, s * 0.062, 0.125),
              axis=(0, 1, 0), lower=-0.6, upper=0.9, velocity=3.0, effort=0.5, doc="positive folds the ear forward")
        link(p + "ear", visuals=[mesh_geometry("ear.obj", rpy=(-s * 0.35, 0, 0), material=FUR)],
             collisions=[mesh_geometry("ear.obj", rpy=(-s * 0.35, 0, 0))])
        joint(p + "ear_roll", "revolute", p + "ear_pitch_link", p + "ear", axis=(-s, 0, 0), lower=-0.3, upper=1.2,
              velocity=3.0, effort=0.5, doc="positive droops the ear outward")

        # Eyes: yaw then pitch, about the eyeball's centre.
        eye = (0.08, s * 0.032, 0.078)
        link(p + "eye_yaw_link")
        joint(p + "eye_yaw", "revolute", "head", p + "eye_yaw_link", xyz=eye, axis=(0, 0, 1), lower=-0.6, upper=0.6,
              velocity=6.0, effort=0.2, doc="positive looks to the robot's left")
        link(p + "eye", visuals=[primitive("sphere", radius=0.014, material=EYE),
                                 primitive("sphere", xyz=(0.011, 0, 0), radius=0.005, material=PUPIL)])
        joint(p + "eye_pitch", "revolute", p + "eye_yaw_link", p + "eye", axis=(0, 1, 0), lower=-0.5, upper=0.5,
              velocity=6.0, effort=0.2, doc="positive looks down")
        # Eyelids, hinged on the eyeball's centre; the upper lid can also tilt.
        link(p + "upper_eyelid_roll_link")
        joint(p + "upper_eyelid_roll", "revolute", "head", p + "upper_eyelid_roll_link", xyz=eye, axis=(1, 0, 0),
              lower=-0.4, upper=0.4, velocity=4.0, effort=0.1, doc="tilts the upper lid (sad / angry)")
        link(p + "upper_eyelid", visuals=[mesh_geometry("eyelid.stl", material=SKIN)])
        joint(p + "upper_eyelid", "revolute", p + "upper_eyelid_roll_link", p + "upper_eyelid", axis=(0, 1, 0),
              lower=-0.3, upper=1.3, velocity=8.0, effort=0.1, doc="positive closes the upper lid")
        link(p + "lower_eyelid", visuals=[mesh_geometry("eyelid.stl", rpy=(math.pi, 0, 0), material=SKIN)])
        joint(p + "lower_eyelid", "revolute", "head", p + "lower_eyelid", xyz=eye, axis=(0, 1, 0),
              lower=-0.9, upper=0.3, velocity=8.0, effort=0.1, doc="negative closes the lower lid")
        # Brows: three points each, sliding up and down on the forehead.
        for part, y in (("inner", 0.014), ("middle", 0.032), ("outer", 0.050)):
            link(p + "brow_" + part, visuals=[mesh_geometry("brow.stl", rpy=(0, 0, 0), material=DARK)])
            joint(p + "brow_" + part, "prismatic", "head", p + "brow_" + part, xyz=(0.082, s * y, 0.102),
                  axis=(0, 0, 1), lower=-0.008, upper=0.012, velocity=0.1, effort=2, doc="positive raises it")
        # Cheek: rises in a smile.
        link(p + "cheek", visuals=[primitive("sphere", radius=0.014, material=FUR)])
        joint(p + "cheek", "prismatic", "head", p + "cheek", xyz=(0.068, s * 0.048, 0.048), axis=(0, 0, 1),
              lower=-0.004, upper=0.01, velocity=0.06, effort=2, doc="positive raises the cheek")
        # Mouth corner: up/down, then out/in.
        link(p + "mouth_corner_raise_link")
        joint(p + "mouth_corner_raise", "prismatic", "head", p + "mouth_corner_raise_link",
              xyz=(0.078, s * 0.028, 0.036), axis=(0, 0, 1), lower=-0.01, upper=0.01, velocity=0.08, effort=2,
              doc="positive raises the corner (smile)")
        link(p + "mouth_corner", visuals=[primitive("sphere", radius=0.005, material=DARK)])
        joint(p + "mouth_corner_stretch", "prismatic", p + "mouth_corner_raise_link", p + "mouth_corner",
              axis=(0, s, 0), lower=-0.005, upper=0.01, velocity=0.08, effort=2,
              doc="positive pulls the corner outward")

    link("nose", visuals=[mesh_geometry("nose.obj", material=DARK)])
    joint("nose_wrinkle", "prismatic", "head", "nose", xyz=(0.094, 0, 0.055), axis=(0, 0, 1), lower=-0.002,
          upper=0.006, velocity=0.05, effort=1, doc="positive wrinkles the nose up")
    for name, y in (("right_upper_lip", -0.015), ("upper_lip", 0.0), ("left_upper_lip", 0.015)):
        link(name, visuals=[primitive("box", size=(0.008, 0.014, 0.005), material=DARK)])
        joint(name, "prismatic", "head", name, xyz=(0.087, y, 0.04), axis=(0, 0, 1), lower=-0.004, upper=0.01,
              velocity=0.08, effort=2, doc="positive raises the lip")
    link("jaw", visuals=[mesh_geometry("jaw.stl", material=FUR)], collisions=[mesh_geometry("jaw.stl")],
         inertial=box_inertial(0.1, 0.07, 0.08, 0.04, (0.04, 0, -0.01)))
    joint("jaw", "revolute", "head", "jaw", xyz=(0.02, 0, 0.05), axis=(0, 1, 0), lower=-0.05, upper=0.5,
          velocity=3.0, effort=2, doc="positive opens the mouth")
    for name, y in (("right_lower_lip", -0.015), ("lower_lip", 0.0), ("left_lower_lip", 0.015)):
        link(name, visuals=[primitive("box", size=(0.008, 0.014, 0.005), material=DARK)])
        joint(name, "prismatic", "jaw", name, xyz=(0.064, y, -0.017), axis=(0, 0, 1), lower=-0.01, upper=0.004,
              velocity=0.08, effort=2, doc="negative lowers the lip")
    link("chin", visuals=[primitive("sphere", radius=0.012, material=FUR)])
    joint("chin", "prismatic", "jaw", "chin", xyz=(0.055, 0, -0.04), axis=(0, 0, 1), lower=-0.004, upper=0.006,
          velocity=0.05, effort=2, doc="positive raises the chin (pushes the lower lip up)")
    return links, joints


# --------------------------------------------------------------------------- URDF


def fmt(values):
    return " ".join(("%.6g" % v) if abs(v) > 1e-12 else "0" for v in values)


def origin_xml(xyz, rpy):
    if all(abs(v) < 1e-12 for v in list(xyz) + list(rpy)):
        return ""
    if all(abs(v) < 1e-12 for v in rpy):
        return '<origin xyz="%s"/>' % fmt(xyz)
    return '<origin xyz="%s" rpy="%s"/>' % (fmt(xyz), fmt(rpy))


def geometry_xml(g):
    kind = g["kind"]
    if kind == "mesh":
        scale = ' scale="%s"' % fmt(g["scale"]) if g.get("scale") else ""
        return '<mesh filename="meshes/%s"%s/>' % (g["file"], scale)
    if kind == "box":
        return '<box size="%s"/>' % fmt(g["size"])
    if kind == "cylinder":
        return '<cylinder radius="%.6g" length="%.6g"/>' % (g["radius"], g["length"])
    if kind == "sphere":
        return '<sphere radius="%.6g"/>' % g["radius"]
    raise ValueError(kind)


def write_urdf(links, joints, path):
    out = ['<?xml version="1.0"?>',
           "<!-- Leo: a tabletop robot after Leonardo (MIT Media Lab). 63 degrees of freedom.",
           "     Generated by generate_leo.py; edit that script, not this file.",
           "     Frame: base_link is on the table-top plane (z = 0), x toward the person across",
           "     the table, y to the robot's left, z up. See README.md. -->",
           '<robot name="leo">']
    for name, rgba in MATERIALS.items():
        out.append('  <material name="%s"><color rgba="%s"/></material>' % (name, fmt(rgba)))
    for l in links:
        out.append('  <link name="%s">' % l.name)
        if l.inertial:
            i = l.inertial
            out.append('    <inertial>%s<mass value="%.4g"/><inertia ixx="%.4g" ixy="0" ixz="0" iyy="%.4g" iyz="0" '
                       'izz="%.4g"/></inertial>' % (origin_xml(i["xyz"], (0, 0, 0)), i["mass"], i["ixx"], i["iyy"],
                                                   i["izz"]))
        for g in l.visuals:
            material = '<material name="%s"/>' % g["material"] if g.get("material") else ""
            out.append("    <visual>%s<geometry>%s</geometry>%s</visual>"
                       % (origin_xml(g["xyz"], g["rpy"]), geometry_xml(g), material))
        for g in l.collisions:
            out.append("    <collision>%s<geometry>%s</geometry></collision>"
                       % (origin_xml(g["xyz"], g["rpy"]), geometry_xml(g)))
        out.append("  </link>")
    for j in joints:
        out.append('  <joint name="%s" type="%s">' % (j.name, j.kind))
        out.append('    <parent link="%s"/><child link="%s"/>' % (j.parent, j.child))
        o = origin_xml(j.xyz, j.rpy)
        if o:
            out.append("    " + o)
        if j.axis:
            out.append('    <axis xyz="%s"/>' % fmt(j.axis))
        if j.kind != "fixed":
            out.append('    <limit lower="%.6g" upper="%.6g" velocity="%.6g" effort="%.6g"/>'
                       % (j.lower, j.upper, j.velocity, j.effort))
        if j.mimic:
            out.append('    <mimic joint="%s" multiplier="%.6g" offset="%.6g"/>' % j.mimic)
        out.append("  </joint>")
    out.append("</robot>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


# --------------------------------------------------------------------------- checks


def rot(axis, angle):
    x, y, z = axis
    n = math.sqrt(x * x + y * y + z * z)
    x, y, z = x / n, y / n, z / n
    c, s, t = math.cos(angle), math.sin(angle), 1 - math.cos(angle)
    return [[t * x * x + c, t * x * y - s * z, t * x * z + s * y],
            [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
            [t * x * z - s * y, t * y * z + s * x, t * z * z + c]]


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def rpy_matrix(rpy):
    r, p, y = rpy
    return matmul(rot((0, 0, 1), y), matmul(rot((0, 1, 0), p), rot((1, 0, 0), r)))


def forward_kinematics(joints, q):
    """World pose (R, t) of every link for joint positions q (by name; mimics follow)."""
    poses = {"base_link": ([[1, 0, 0], [0, 1, 0], [0, 0, 1]], [0.0, 0.0, 0.0])}
    by_child = {j.child: j for j in joints}
    by_name = {j.name: j for j in joints}

    def position(j):
        if j.mimic:
            leader, multiplier, offset = j.mimic
            return multiplier * position(by_name[leader]) + offset
        return q.get(j.name, 0.0)

    def pose(link):
        if link not in poses:
            j = by_child[link]
            R, t = pose(j.parent)
            t = [t[i] + sum(R[i][k] * j.xyz[k] for k in range(3)) for i in range(3)]
            R = matmul(R, rpy_matrix(j.rpy))
            if j.kind in ("revolute", "continuous"):
                R = matmul(R, rot(j.axis, position(j)))
            elif j.kind == "prismatic":
                d = position(j)
                t = [t[i] + sum(R[i][k] * j.axis[k] * d for k in range(3)) for i in range(3)]
            poses[link] = (R, t)
        return poses[link]

    for j in joints:
        pose(j.child)
    return poses


# A pose that puts the right fingertip on the table in front of the robot.
REACH_POSE = {"torso_pitch": 0.2, "right_shoulder_pitch": 0.9, "right_elbow": 0.6, "right_wrist_pitch": 0.0}


def table_reach_pose(joints):
    """Sets the right shoulder pitch of REACH_POSE so the fingertip is 1 cm above the table."""
    q = dict(REACH_POSE)
    lo, hi = 0.0, 2.0
    for _ in range(60):
        q["right_shoulder_pitch"] = (lo + hi) / 2
        z = forward_kinematics(joints, q)["right_fingertip"][1][2]
        if z > 0.01:  # raising the arm raises the fingertip
            hi = q["right_shoulder_pitch"]
        else:
            lo = q["right_shoulder_pitch"]
    q["right_shoulder_pitch"] = round(q["right_shoulder_pitch"], 4)
    return q


def write_readme(links, joints, meshes, reach):
    dof = [j for j in joints if j.kind != "fixed" and not j.mimic]
    neutral = forward_kinematics(joints, {})
    reached = forward_kinematics(joints, reach)
    head_top = neutral["head"][1][2] + 0.145
    ear_top = max(neutral[s + "_ear"][1][2] for s in ("left", "right")) + 0.13
    tip = neutral["right_fingertip"][1]
    rtip = reached["right_fingertip"][1]
    shoulder = neutral["right_shoulder_pitch_link"][1]
    on_table = []
    for tp in [0.05 * i for i in range(-5, 11)]:
        for sp in [0.1 * i for i in range(0, 20)]:
            for el in [0.1 * i for i in range(0, 24)]:
                t = forward_kinematics(joints, {"torso_pitch": tp, "right_shoulder_pitch": sp,
                                                "right_elbow": el})["right_fingertip"][1]
                if 0.0 <= t[2] <= 0.02:
                    on_table.append(t[0])
    reach_x = (min(on_table), max(on_table))
    rows = []
    for j in joints:
        if j.kind == "fixed":
            continue
        unit = "m" if j.kind == "prismatic" else "rad"
        kind = j.kind + (" (mimic)" if j.mimic else "")
        rows.append("| `%s` | %s | %s | %.4g .. %.4g %s | %.4g %s/s | %s |"
                    % (j.name, kind, "`%s`" % j.child, j.lower, j.upper, unit, j.velocity, unit, j.doc))
    def group(name):
        bare = name.split("_", 1)[1] if name.startswith(("left_", "right_")) else name
        for label, parts in (("torso", ("torso_",)), ("arms", ("shoulder_", "elbow", "wrist_")),
                             ("hands", ("thumb_", "index", "middle", "ring")), ("neck and head", ("neck_", "head_")),
                             ("ears", ("ear_",)), ("eyes", ("eye_",)), ("eyelids", ("upper_eyelid", "lower_eyelid")),
                             ("brows", ("brow_",)),
                             ("cheeks, nose, mouth, lips, jaw, chin", ("cheek", "nose_", "mouth_", "upper_lip",
                                                                       "lower_lip", "jaw", "chin"))):
            if bare.startswith(parts):
                return label
        raise ValueError(name)

    counts, labels = {}, []
    for j in dof:
        label = group(j.name)
        if label not in counts:
            labels.append(label)
            counts[label] = 0
        counts[label] += 1
    assert sum(counts.values()) == len(dof)
    counts = ["%s %d" % (label, counts[label]) for label in labels]
    formats = sorted({g["file"] for l in links for g in l.visuals + l.collisions if g["kind"] == "mesh"})
    text = f"""# Leo

Leo is selfsim's robot: a tabletop robot after Leonardo (MIT Media Lab), about
0.8 m tall, standing on a pedestal behind a table across which a person stands. It
has **{len(dof)} degrees of freedom** ({", ".join(counts)}),
{len(links)} links and {len(joints)} joints ({sum(1 for j in joints if j.mimic)} mimic joints, which follow the index fingers, and
{sum(1 for j in joints if j.kind == "fixed")} fixed joints, to the fingertips).

Everything here is generated by `generate_leo.py` (Python 3 standard library only):
`leo.urdf`, the meshes under `meshes/` and this README. Edit the script and rerun it:

    python3 configs/robots/leo/generate_leo.py

Inspect the model with

    selfsim robot info configs/robots/leo/leo.urdf [--json]

Mesh paths in the URDF are relative to its folder, so no package path is needed.

## Frame

- `base_link` is the robot's root and the world frame of a scene with Leo: its origin
  is on the **table-top plane (z = 0)**, directly under the torso-yaw axis.
- **x** points forward, toward the person across the table; **y** to the robot's left;
  **z** up. Units are metres and radians.
- The table's near edge is 0.10 m in front of the base (x = 0.10), its top at z = 0;
  the robot's pedestal (a collision box) fills x -0.14 .. 0.10, |y| < 0.13, z -0.30 .. 0
  under the table-top plane, behind the table.
- At the zero configuration Leo stands upright, arms hanging at its sides (palms facing
  the body), face neutral. Its shoulders are at z = {shoulder[2]:.2f} m, |y| = {abs(shoulder[1]):.3f} m; the top
  of the head at about z = {head_top:.2f} m, the ear tips at about z = {ear_top:.2f} m. The right
  fingertip hangs at ({tip[0]:.3f}, {tip[1]:.3f}, {tip[2]:.3f}).
- Reach: from the shoulder to the index fingertip is 0.465 m (upper arm 0.18, forearm
  0.16, palm 0.072, index finger 0.055). With `{", ".join("%s = %g" % kv for kv in reach.items())}`
  the right fingertip is at ({rtip[0]:.3f}, {rtip[1]:.3f}, {rtip[2]:.3f}): 1 cm above the table, {rtip[0] - 0.10:.2f} m past its
  edge. With the torso pitch, shoulder pitch and elbow alone, the right fingertip
  touches the table (z 0 .. 0.02) anywhere from x = {reach_x[0]:.2f} to {reach_x[1]:.2f} along the
  shoulder line; shoulder roll and yaw sweep it sideways.

## Joints

Joint names are systematic: `left_` / `right_` for sided parts, then the body part and
the motion (`right_shoulder_pitch`, `left_elbow`, `left_brow_inner`, `jaw`). Axes are
mirrored between the sides so that a positive value means the same motion on both.
Links are named for body parts; links that exist only between two axes of one joint
group end in `_link`. The end effectors are `right_fingertip` and `left_fingertip`
(the tips of the index fingers).

| joint | type | moves link | limits | velocity | positive means |
|---|---|---|---|---|---|
""" + "\n".join(rows) + f"""

## Geometry

Body links (hips, torso, upper arms, forearms, hands, neck, head, ears, jaw) collide as
meshes, each a convex-ish solid (the collision guard takes one convex hull per link
mesh); the pedestal is a box, shoulders spheres, fingers and thumbs cylinders. Face
parts (eyes, eyelids, brows, cheeks, nose, lips, mouth corners, chin) are visual only.

Meshes: {", ".join("`%s`" % f for f in formats)}. Formats are mixed on purpose: binary STL,
COLLADA (`torso.dae` is Z_UP; `head.dae` is written Y_UP and must be loaded with its up
axis honoured to come out upright) and OBJ. The finger visual `finger.stl` is a unit rod
scaled by each finger's length in the URDF.
"""
    with open(os.path.join(HERE, "README.md"), "w") as f:
        f.write(text)


def main():
    os.makedirs(MESHES, exist_ok=True)
    meshes = make_meshes()
    writers = {".stl": write_stl, ".obj": write_obj}
    for name, mesh in sorted(meshes.items()):
        if name == "torso.dae":
            write_dae(name, mesh, "Z_UP")
        elif name == "head.dae":
            write_dae(name, mesh, "Y_UP")
        else:
            writers[os.path.splitext(name)[1]](name, mesh)
    links, joints = build()
    names = [l.name for l in links]
    assert len(set(names)) == len(names), "duplicate link names"
    assert len({j.name for j in joints}) == len(joints), "duplicate joint names"
    assert all(j.parent in names and j.child in names for j in joints)
    dof = [j for j in joints if j.kind != "fixed" and not j.mimic]
    assert len(dof) == 63, len(dof)
    write_urdf(links, joints, os.path.join(HERE, "leo.urdf"))
    reach = table_reach_pose(joints)
    write_readme(links, joints, meshes, reach)
    print("leo.urdf: %d links, %d joints, %d degrees of freedom; %d meshes" %
          (len(links), len(joints), len(dof), len(meshes)))
    print("reach pose:", reach)


if __name__ == "__main__":
    main()
