#!/usr/bin/python3
"""Generate the sample humanoid's trajectories (standard library only, deterministic):

data/humanoid/hands-approach.csv: the humanoid moves its hands toward each other until they would
touch, then away (the scenario of the paper's Fig. 8).

Both arms move mirror-symmetrically (equal joint values, mirrored axes). Upper-arm roll (Arm2)
goes from -0.2 rad (hands far apart) to -0.95 rad (hand meshes intersect) and back, with a
smooth cosine profile; the shoulder pitch and elbow wiggle a little so that several joints move.
Velocities are written as exact derivatives (<joint>.vel columns). The largest acceleration is
printed; it stays far below the paper's a_max = 20 rad/s^2, so the checker's intervals (eq. 35-37)
bound the real motion.

data/humanoid/all-joints.csv: every independent joint moves in every cycle (the checker
benchmark's worst case: no joint interval repeats, so every swept volume is swept anew and every
pair's GJK state restarts each cycle). Joint j follows q_j = c_j + A_j sin(2 pi k_j t / T + p_j)
around the hands-apart pose, with k_j, p_j and A_j drawn from a seeded random.Random, T = 5 s and
the samples t = 0 .. T - dt: the motion is periodic, so a cyclic replay is continuous. A_j is
capped so that |qd| <= 60 % of the joint's velocity limit and |qdd| <= 50 % of a_max = 20 rad/s^2
(and q stays within the position limits), so the intervals are those of a feasible motion.
"""
import json
import math
import os
import random

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "data", "humanoid")
OUT = os.path.join(DATA, "hands-approach.csv")
OUT_ALL = os.path.join(DATA, "all-joints.csv")

JOINTS = (["torso0", "torso1", "torso3"] + [f"lArm{i}" for i in range(7)] +
          [f"rArm{i}" for i in range(7)] + ["neck0", "neck1"])
DT = 0.01        # control cycle [s], as in the paper
HOLD = 0.5       # standstill before and after [s]
MOVE = 4.0       # approach and retreat [s]
ARM_FAR = [-0.9, 0.4, -0.2, -1.2, 0.0, 0.0, 0.0]
ARM_NEAR = [-0.9, 0.4, -0.95, -1.2, 0.0, 0.0, 0.0]
WIGGLE = {0: 0.15, 3: -0.2}   # extra motion of shoulder pitch and elbow [rad]


def profile(t):
    """s(t) in [0, 1] and its first two derivatives: 0 -> 1 -> 0 over MOVE, cosine shaped."""
    if t < HOLD or t > HOLD + MOVE:
        return 0.0, 0.0, 0.0
    w = 2 * math.pi / MOVE
    x = t - HOLD
    return (1 - math.cos(w * x)) / 2, w * math.sin(w * x) / 2, w * w * math.cos(w * x) / 2


def arm(t):
    s, ds, dds = profile(t)
    w2 = math.pi / MOVE  # the wiggle runs at half the frequency: sin(w2 x) over the move
    x = min(max(t - HOLD, 0.0), MOVE)
    moving = HOLD <= t <= HOLD + MOVE
    q, qd, qdd = [], [], []
    for i in range(7):
        amplitude = WIGGLE.get(i, 0.0)
        wig = amplitude * math.sin(w2 * x) ** 2
        dwig = amplitude * 2 * math.sin(w2 * x) * math.cos(w2 * x) * w2 if moving else 0.0
        ddwig = amplitude * 2 * w2 * w2 * math.cos(2 * w2 * x) if moving else 0.0
        q.append(ARM_FAR[i] + (ARM_NEAR[i] - ARM_FAR[i]) * s + wig)
        qd.append((ARM_NEAR[i] - ARM_FAR[i]) * ds + dwig)
        qdd.append((ARM_NEAR[i] - ARM_FAR[i]) * dds + ddwig)
    return q, qd, qdd


def write_csv(path, rows):
    """rows: (t, q, qd) per cycle, q and qd in JOINTS order."""
    lines = ["t," + ",".join(JOINTS) + "," + ",".join(j + ".vel" for j in JOINTS)]
    for t, q, qd in rows:
        lines.append(f"{t:.2f}," + ",".join(repr(round(v, 12)) for v in q + qd))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def hands_approach():
    steps = int(round((2 * HOLD + MOVE) / DT)) + 1
    max_acc = 0.0
    rows = []
    for k in range(steps):
        t = k * DT
        q_arm, qd_arm, qdd_arm = arm(t)
        max_acc = max(max_acc, max(abs(a) for a in qdd_arm))
        q = [0.0, 0.0, 0.0] + q_arm + q_arm + [0.0, 0.0]
        qd = [0.0, 0.0, 0.0] + qd_arm + qd_arm + [0.0, 0.0]
        rows.append((t, q, qd))
    write_csv(OUT, rows)
    print(f"wrote {OUT}: {steps} cycles of {DT} s, max |acceleration| {max_acc:.2f} rad/s^2")


SEED = 20260315
PERIOD = 5.0                 # [s]
HOME = {f"{side}Arm{i}": v for side in "lr" for i, v in enumerate(ARM_FAR)}
AMPLITUDE = {"torso": 0.2, "Arm": 0.3, "neck": 0.4}  # largest amplitude per joint group [rad]
VEL_SHARE = 0.6              # of the joint's velocity limit
ACC_LIMIT = 0.5 * 20.0       # of the paper's a_max [rad/s^2]


def all_joints():
    with open(os.path.join(DATA, "model.json")) as f:
        frames = {fr["name"]: fr["joint"] for fr in json.load(f)["frames"] if fr.get("joint")}
    rng = random.Random(SEED)
    motions = []
    for name in JOINTS:
        joint = frames[name]
        centre = HOME.get(name, 0.0)
        k = rng.randint(1, 5)                  # cycles per period
        w = 2 * math.pi * k / PERIOD
        phase = rng.uniform(0.0, 2 * math.pi)
        group = next(g for g in AMPLITUDE if g in name)
        amplitude = rng.uniform(0.5, 1.0) * AMPLITUDE[group]
        amplitude = min(amplitude, VEL_SHARE * joint["velocity"] / w, ACC_LIMIT / (w * w),
                        centre - joint["lower"], joint["upper"] - centre)
        motions.append((centre, amplitude, w, phase))
    steps = int(round(PERIOD / DT))
    rows = []
    for n in range(steps):
        t = n * DT
        q = [c + a * math.sin(w * t + p) for c, a, w, p in motions]
        qd = [a * w * math.cos(w * t + p) for c, a, w, p in motions]
        rows.append((t, q, qd))
    write_csv(OUT_ALL, rows)
    max_vel = max(a * w / frames[j]["velocity"] for j, (c, a, w, p) in zip(JOINTS, motions))
    max_acc = max(a * w * w for c, a, w, p in motions)
    print(f"wrote {OUT_ALL}: {steps} cycles of {DT} s, all {len(JOINTS)} joints moving, "
          f"max |velocity| {100 * max_vel:.0f} % of the limit, max |acceleration| "
          f"{max_acc:.2f} rad/s^2")


def main():
    hands_approach()
    all_joints()


if __name__ == "__main__":
    main()
