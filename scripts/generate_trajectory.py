#!/usr/bin/python3
"""Generate data/humanoid/hands-approach.csv: the sample humanoid moves its hands toward each
other until they would touch, then away (the scenario of the paper's Fig. 8).

Both arms move mirror-symmetrically (equal joint values, mirrored axes). Upper-arm roll (Arm2)
goes from -0.2 rad (hands far apart) to -0.95 rad (hand meshes intersect) and back, with a
smooth cosine profile; the shoulder pitch and elbow wiggle a little so that several joints move.
Velocities are written as exact derivatives (<joint>.vel columns). The largest acceleration is
printed; it stays far below the paper's a_max = 20 rad/s^2, so the checker's intervals (eq. 35-37)
bound the real motion. Standard library only, deterministic.
"""
import math
import os

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "data", "humanoid", "hands-approach.csv")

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


def main():
    steps = int(round((2 * HOLD + MOVE) / DT)) + 1
    max_acc = 0.0
    lines = ["t," + ",".join(JOINTS) + "," + ",".join(j + ".vel" for j in JOINTS)]
    for k in range(steps):
        t = k * DT
        q_arm, qd_arm, qdd_arm = arm(t)
        max_acc = max(max_acc, max(abs(a) for a in qdd_arm))
        q = [0.0, 0.0, 0.0] + q_arm + q_arm + [0.0, 0.0]
        qd = [0.0, 0.0, 0.0] + qd_arm + qd_arm + [0.0, 0.0]
        lines.append(f"{t:.2f}," + ",".join(repr(round(v, 12)) for v in q + qd))
    with open(OUT, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {OUT}: {steps} cycles of {DT} s, max |acceleration| {max_acc:.2f} rad/s^2")


if __name__ == "__main__":
    main()
