#!/usr/bin/env python3
"""Writes the project's own small motion-capture clips, robots/capture/wave.bvh and bow.bvh.

They stand in for what a capture session records: a human skeleton (centimetres, Y up, facing +Z,
arms hanging in the rest pose), every joint's rotation in Zrotation Xrotation Yrotation order, at
30 frames per second, with the small frame-to-frame jitter real capture has. The performed motion
is the humanoid26's hand-written wave and bow (robots/humanoid26/motions/), expressed in the
skeleton's frames; tests/motion/bvh_test.cpp retargets the clips back through
robots/humanoid26/capture/*.mapping.xml and compares. Run it again only to change the clips:
  python3 scripts/gen_capture.py
"""
import math
import os
import random

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "robots", "capture")
FPS = 30

# name, parent, offset (cm), channels: 6 for the root, 3 for every other joint; end-site offsets.
SKELETON = [
    ("Hips", None, (0, 95, 0)), ("Spine", "Hips", (0, 10, 0)), ("Chest", "Spine", (0, 15, 0)),
    ("Neck", "Chest", (0, 20, 0)), ("Head", "Neck", (0, 10, 0)),
    ("RightShoulder", "Chest", (-5, 15, 0)), ("RightArm", "RightShoulder", (-13, 0, 0)),
    ("RightForeArm", "RightArm", (0, -28, 0)), ("RightHand", "RightForeArm", (0, -25, 0)),
    ("LeftShoulder", "Chest", (5, 15, 0)), ("LeftArm", "LeftShoulder", (13, 0, 0)),
    ("LeftForeArm", "LeftArm", (0, -28, 0)), ("LeftHand", "LeftForeArm", (0, -25, 0)),
    ("RightUpLeg", "Hips", (-10, -5, 0)), ("RightLeg", "RightUpLeg", (0, -42, 0)),
    ("RightFoot", "RightLeg", (0, -40, 0)),
    ("LeftUpLeg", "Hips", (10, -5, 0)), ("LeftLeg", "LeftUpLeg", (0, -42, 0)), ("LeftFoot", "LeftLeg", (0, -40, 0)),
]
END_SITES = {"Head": (0, 15, 0), "RightHand": (0, -10, 0), "LeftHand": (0, -10, 0),
             "RightFoot": (0, -5, 12), "LeftFoot": (0, -5, 12)}


def rot(axis, angle):
    c, s = math.cos(angle), math.sin(angle)
    if axis == "x":
        return [[1, 0, 0], [0, c, -s], [0, s, c]]
    if axis == "y":
        return [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def product(*pairs):
    """The rotation R_a1(t1) R_a2(t2) ... for (axis, angle) pairs, in the skeleton's axes."""
    r = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    for axis, angle in pairs:
        r = mul(r, rot(axis, angle))
    return r


def zxy_degrees(r):
    """Angles (degrees) a, b, c with R = Rz(a) Rx(b) Ry(c), the order the channels list."""
    b = math.asin(max(-1.0, min(1.0, r[2][1])))
    a = math.atan2(-r[0][1], r[1][1])
    c = math.atan2(-r[2][0], r[2][2])
    check = product(("z", a), ("x", b), ("y", c))
    assert all(abs(check[i][j] - r[i][j]) < 1e-9 for i in range(3) for j in range(3))
    return [math.degrees(v) for v in (a, b, c)]


def ease(u):
    u = max(0.0, min(1.0, u))
    return u * u * u * (10 - 15 * u + 6 * u * u)


def write(name, seconds, pose_at, seed):
    """pose_at(t) -> {joint: rotation matrix}; joints it leaves out stay at the rest pose."""
    rng = random.Random(seed)
    frames = int(round(seconds * FPS)) + 1
    lines = ["HIERARCHY"]
    children = {}
    for joint, parent, _ in SKELETON:
        children.setdefault(parent, []).append(joint)
    offsets = {joint: offset for joint, _, offset in SKELETON}

    def emit(joint, depth):
        pad = "  " * depth
        lines.append(pad + ("ROOT " if depth == 0 else "JOINT ") + joint)
        lines.append(pad + "{")
        lines.append(pad + "  OFFSET %g %g %g" % offsets[joint])
        lines.append(pad + ("  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation" if depth == 0
                            else "  CHANNELS 3 Zrotation Xrotation Yrotation"))
        for child in children.get(joint, []):
            emit(child, depth + 1)
        if joint in END_SITES:
            lines.append(pad + "  End Site")
            lines.append(pad + "  {")
            lines.append(pad + "    OFFSET %g %g %g" % END_SITES[joint])
            lines.append(pad + "  }")
        lines.append(pad + "}")

    emit("Hips", 0)
    lines += ["MOTION", "Frames: %d" % frames, "Frame Time: %.7f" % (1.0 / FPS)]
    for f in range(frames):
        t = f / FPS
        pose = pose_at(t)
        values = [0.0, 95.0 + rng.uniform(-0.05, 0.05), 0.0]
        for joint, _, _ in SKELETON:
            r = pose.get(joint, product())
            values += [v + rng.uniform(-0.1, 0.1) for v in zxy_degrees(r)]  # capture jitter, degrees
        lines.append(" ".join("%.4f" % v for v in values))
    with open(os.path.join(ROOT, name + ".bvh"), "w") as out:
        out.write("\n".join(lines) + "\n")


# The skeleton's axes against the robot's: robot x (forward) is the skeleton's Z, robot y (left)
# its X, robot z (up) its Y. A robot joint about its y axis is a rotation about the skeleton's X.
def wave_pose(t):
    elbow = -1.5 + 0.4 * math.sin(2 * math.pi * t)
    return {
        "RightArm": product(("x", 0.0), ("z", -1.4), ("y", -1.5)),   # shoulder pitch, roll, yaw
        "RightForeArm": product(("x", elbow)),
        "Spine": product(("z", 0.03 * math.sin(2 * math.pi * t))),  # the performer sways a little
        "LeftArm": product(("z", 0.1), ("x", 0.05 * math.sin(2 * math.pi * t))),
    }


def bow_pose(t):
    # Down over the first second, held, back up in the third (the hand-written bow's way-points).
    depth = ease(t) if t < 1 else 1.0 if t < 2 else 1 - ease(t - 2)
    hip = -0.05 - 0.5 * depth
    return {
        "Hips": product(("x", -(hip + 0.05))),  # the pelvis pitches forward; the legs stay upright
        "Neck": product(("y", 0.0), ("x", 0.5 * depth)),
        "RightUpLeg": product(("y", 0.0), ("z", 0.0), ("x", hip)),
        "LeftUpLeg": product(("y", 0.0), ("z", 0.0), ("x", hip)),
        "RightLeg": product(("x", 0.1)), "LeftLeg": product(("x", 0.1)),
        "RightFoot": product(("x", -0.05)), "LeftFoot": product(("x", -0.05)),
    }


if __name__ == "__main__":
    os.makedirs(ROOT, exist_ok=True)
    write("wave", 1.0, wave_pose, seed=1)
    write("bow", 3.0, bow_pose, seed=2)
