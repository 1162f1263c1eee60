#!/usr/bin/python3
"""Generate data/humanoid/: the project's own Justin-like upper-body humanoid.

Run as `/usr/bin/python3 scripts/generate_humanoid.py` from anywhere; it writes
<repo>/data/humanoid/{humanoid.urdf, meshes/*} and prints a summary. Python 3
standard library only, fully deterministic: every run writes byte-identical files.

The robot
---------
An upper body shaped like DLR's Justin (paper Fig. 3), 20 joints, 26 collision bodies. Frames
follow URDF/ROS conventions: x forward, y left, z up; lengths in m, angles in rad.

    base                       hip pedestal (chamfered box), root link, top face at z = 0
    torso0   yaw   (z)         turntable on the base
    torso1   pitch (y)         lower torso segment, 0.12 above torso0
    torso2   pitch (y)         upper torso segment, 0.22 above torso1; <mimic torso1 x -1> so
                               the chest stays upright while the hip leans (19 independent DOF)
    torso3   pitch (y)         chest (rounded box), 0.20 above torso2
      backpack  (fixed)        electronics box behind the chest
      lShoulder (fixed)        shoulder actuator housing, y = +0.13 in the chest frame
        lArm0 .. lArm6         7-joint LWR-like arm: shoulder pitch (y), shoulder roll (x),
                               upper-arm roll (z), elbow (y), forearm roll (z), wrist pitch (y),
                               flange roll (z); upper arm 0.30, forearm 0.30
          lHand (fixed)        hand (chamfered box 0.06 x 0.10 x 0.15) on the lArm6 flange
      rShoulder, rArm0 .. rArm6, rHand   the mirror image (y -> -y)
      neck0    pan  (z)        neck, 0.28 above torso3
        neck1  tilt (y)        head (rounded box)

At the zero configuration the arms hang straight down, arm axes 0.45 apart (shoulder width),
shoulder joints 0.74 above the base. The right arm is the mirror image of the left one: its joint
axes are -M a (M = diag(1, -1, 1), a the left axis; rotation axes are pseudovectors), so equal
joint values give mirror-image poses and the left and right links share one mesh file each.

Hands together (the demo moves the hands toward each other until they touch); left and right
joint values are equal, all other joints 0:
    HANDS_APART  lArm0..6 = rArm0..6 = (-0.9, 0.4, -0.81, -1.2, 0.0, 0.0, 0.0)
                 the hand meshes are about 5 cm apart (the summary prints the exact value),
                 and no pair of non-ignored bodies touches
    HANDS_CLASH  lArm0..6 = rArm0..6 = (-0.9, 0.4, -0.95, -1.2, 0.0, 0.0, 0.0)
                 the hand meshes intersect (upper arms rolled further inward)
The generator checks both claims every run (see check_hand_configurations).

Meshes (data/humanoid/meshes/)
------------------------------
CAD-like tessellations of three primitive kinds; a link may combine convex pieces in one file
(each piece a closed, outward oriented triangle mesh; pieces overlap but share no vertex):
  rounded cylinder (R, L, f): cylinder of radius R and length L along an axis whose rims are
      rounded with fillet radius f (f = R: capsule) = cylinder(R - f, L - 2f) + ball(f);
      tessellated by revolving its profile (flat end discs with a centre vertex and rings,
      finely sampled fillet arcs, a few rings on the wall).
  rounded box (H, f): box of half extents H with all edges and corners rounded by f
      = box(H - f) + ball(f); flat faces, quarter-cylinder edges, sphere-octant corners.
  chamfered box (H, c): box of half extents H with 45-degree chamfers of leg c on all 12 edges
      and the corners cut = box(H - c) + c * octahedron; 24 vertices at the permutations of
      (+-H_x, +-(H_y - c), +-(H_z - c)), faces subdivided into grids.
Rounded and chamfered boxes are generated on one lattice: a grid on the surface of a cube whose
knots along each axis carry an inner-box coordinate and a normal component; a lattice vertex is
inner point + f * normalize(w) (L2 for rounded, L1 for chamfered), so every vertex lies exactly
on the analytic surface (up to the file's number precision: float32 in STL, 7 decimals in OBJ).
Meshes are in their link's own frame, the collision and visual origins are the identity.

SSCH bodies (the generator's own checks)
----------------------------------------
data/humanoid/model.json is fitted from the URDF by ssch-fit (README, "The sample robot"). The
generator derives analytic SSCHs of its primitives only to check its demo configurations (no
pair collides at HANDS_APART). Each is derived from the primitives, then 2e-6 m is added to the
radius to cover the rounding of mesh coordinates:
  rounded cylinder -> the segment between the fillet-circle centres, radius R (exact for f = R);
      valid because cylinder(R - f) lies within R - f of the axis segment.
  rounded box      -> the 8 inner corners (H - f), radius f (exact).
  chamfered box    -> the 8 inner corners (H - c), radius c: conservative because the chamfered
      box is box(H - c) + c * octahedron and the octahedron lies in the ball of radius c; tight
      in that all 24 vertices touch the bound (largest excess (1 - 1/sqrt 2) c at the middle of
      each chamfer face). The exact 24-point SSCH with radius 0 would have 3x the points, which
      the circ2 sweeps multiply.
  several pieces   -> union of the points, radius the largest (paper eq. 20).
Links on fixed joints (lShoulder, rShoulder, backpack, lHand, rHand) are merged into the parent
frame: the body uses the parent's frame and its points are transformed into it. The checks
leave out every pair of bodies in the same or in parent/child frames and every other pair whose
SSCHs overlap at the zero configuration (GJK with a certified lower bound), as ssch-fit does.
"""

import math
import os
import struct
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "data", "humanoid")
RADIUS_MARGIN = 2e-6  # covers float32 / 7-decimal rounding of the mesh coordinates
DENSITY = 1000.0  # kg/m^3

# The two demo configurations (see the docstring); arm joint values 0..6, equal for both arms.
HANDS_APART = (-0.9, 0.4, -0.81, -1.2, 0.0, 0.0, 0.0)
HANDS_CLASH = (-0.9, 0.4, -0.95, -1.2, 0.0, 0.0, 0.0)

# --------------------------------------------------------------------------------------------
# small vector algebra on tuples


def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def scale(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a):
    return math.sqrt(dot(a, a))


def mat_vec(m, v):
    return tuple(m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2] for i in range(3))


def mat_mul(a, b):
    return tuple(tuple(sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3))
                 for i in range(3))


IDENTITY = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def rpy_matrix(rpy):
    """URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    if r == 0.0 and p == 0.0 and y == 0.0:
        return IDENTITY
    cr, sr, cp, sp = math.cos(r), math.sin(r), math.cos(p), math.sin(p)
    cy, sy = math.cos(y), math.sin(y)
    return ((cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
            (sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
            (-sp, cp * sr, cp * cr))


def axis_angle_matrix(axis, angle):
    x, y, z = axis
    c, s = math.cos(angle), math.sin(angle)
    t = 1.0 - c
    return ((t * x * x + c, t * x * y - s * z, t * x * z + s * y),
            (t * x * y + s * z, t * y * y + c, t * y * z - s * x),
            (t * x * z - s * y, t * y * z + s * x, t * z * z + c))


class Pose:
    """Rigid transform p -> R p + t."""

    def __init__(self, rot=IDENTITY, trans=(0.0, 0.0, 0.0)):
        self.rot = rot
        self.trans = trans

    @staticmethod
    def from_origin(xyz, rpy):
        return Pose(rpy_matrix(rpy), tuple(xyz))

    def apply(self, p):
        if self.rot is IDENTITY:
            return add(p, self.trans)
        return add(mat_vec(self.rot, p), self.trans)

    def compose(self, other):
        """self * other."""
        rot = self.rot if other.rot is IDENTITY else (
            other.rot if self.rot is IDENTITY else mat_mul(self.rot, other.rot))
        return Pose(rot, self.apply(other.trans))

# --------------------------------------------------------------------------------------------
# primitives: tessellation, surface check, SSCH bound

def to_axis(p, axis):
    """Maps a point of a z-aligned construction onto `axis` by a cyclic (proper) permutation."""
    x, y, z = p
    if axis == "z":
        return (x, y, z)
    if axis == "x":
        return (z, x, y)
    return (y, z, x)  # "y"


class RoundedCylinder:
    shape = "rounded_cylinder"

    def __init__(self, axis, center, R, L, f, n_theta=48, n_disc=2, n_fillet=8, n_side=4):
        assert 0.0 < f <= R and L >= 2.0 * f
        self.axis, self.center, self.R, self.L, self.f = axis, tuple(center), R, L, f
        self.n_theta, self.n_disc, self.n_fillet, self.n_side = n_theta, n_disc, n_fillet, n_side

    def params(self):
        return {"shape": self.shape, "axis": self.axis, "center": list(self.center),
                "radius": self.R, "length": self.L, "fillet": self.f}

    def profile(self):
        """(rho, z) from the bottom pole to the top pole, every point on the analytic outline."""
        R, f, h = self.R, self.f, self.L / 2.0
        inner = R - f
        prof = [(0.0, -h)]
        if inner > 0.0:
            prof += [(inner * i / self.n_disc, -h) for i in range(1, self.n_disc + 1)]
        for i in range(1, self.n_fillet + 1):
            t = -0.5 * math.pi + 0.5 * math.pi * i / self.n_fillet
            prof.append((inner + f * math.cos(t), -h + f + f * math.sin(t)))
        wall = h - f
        if wall > 0.0:
            for i in range(1, self.n_side):
                prof.append((R, -wall + 2.0 * wall * i / self.n_side))
            prof.append((R, wall))
        for i in range(1, self.n_fillet):
            t = 0.5 * math.pi * i / self.n_fillet
            prof.append((inner + f * math.cos(t), h - f + f * math.sin(t)))
        if inner > 0.0:  # else the fillet ends at the pole
            prof += [(inner * i / self.n_disc, h) for i in range(self.n_disc, 0, -1)]
        prof.append((0.0, h))
        return prof

    def mesh(self):
        prof = self.profile()
        n = self.n_theta
        verts = []
        rings = []
        cs = [(math.cos(2.0 * math.pi * j / n), math.sin(2.0 * math.pi * j / n)) for j in range(n)]
        for k, (rho, z) in enumerate(prof):
            if k == 0 or k == len(prof) - 1:
                rings.append([len(verts)] * n)
                verts.append((0.0, 0.0, z))
            else:
                rings.append(list(range(len(verts), len(verts) + n)))
                verts += [(rho * c, rho * s, z) for c, s in cs]
        tris = []
        last = len(prof) - 2
        for k in range(len(prof) - 1):
            a, b = rings[k], rings[k + 1]
            for j in range(n):
                j1 = (j + 1) % n
                if k == 0:
                    tris.append((a[0], b[j1], b[j]))
                elif k == last:
                    tris.append((a[j], a[j1], b[0]))
                else:
                    tris.append((a[j], a[j1], b[j1]))
                    tris.append((a[j], b[j1], b[j]))
        verts = [add(to_axis(v, self.axis), self.center) for v in verts]
        return verts, tris

    def local(self, p):
        """Coordinates in the z-aligned construction frame."""
        q = sub(p, self.center)
        if self.axis == "z":
            return q
        if self.axis == "x":
            return (q[1], q[2], q[0])
        return (q[2], q[0], q[1])

    def surface_error(self, p):
        x, y, z = self.local(p)
        rho = math.hypot(x, y)
        d = math.hypot(max(rho - (self.R - self.f), 0.0), max(abs(z) - (self.L / 2 - self.f), 0.0))
        return abs(d - self.f)

    def ssch(self):
        h = self.L / 2.0 - self.f
        pts = [add(to_axis((0.0, 0.0, -h), self.axis), self.center),
               add(to_axis((0.0, 0.0, h), self.axis), self.center)]
        return pts, self.R

    def ssch_error(self, p):
        """Distance of p to the SSCH's point hull minus its radius (<= 0: inside)."""
        x, y, z = self.local(p)
        h = self.L / 2.0 - self.f
        return math.hypot(math.hypot(x, y), max(abs(z) - h, 0.0)) - self.R

def box_knots(half, f, n_arc, n_flat, kind):
    """Per-axis knots (inner coordinate, normal component) of the cube lattice."""
    a = half - f
    assert a > 0.0

    def w_of(i):  # i = 0..n_arc, from the flat/round transition to the cube edge (w = 1)
        if i == n_arc:
            return 1.0
        if kind == "rounded":
            return math.tan(0.25 * math.pi * i / n_arc)
        s = 0.5 * i / n_arc  # chamfer: uniform spacing across the chamfer face
        return s / (1.0 - s)

    knots = [(-a, -w_of(i)) for i in range(n_arc, 0, -1)]
    knots += [(-a + 2.0 * a * i / n_flat, 0.0) for i in range(n_flat)]
    knots.append((a, 0.0))
    knots += [(a, w_of(i)) for i in range(1, n_arc + 1)]
    return knots


class LatticeBox:
    """Rounded box (kind 'rounded') or chamfered box (kind 'chamfered') on a cube lattice."""

    def __init__(self, kind, center, half, f, n_arc, n_flat):
        assert kind in ("rounded", "chamfered")
        self.kind, self.center, self.half, self.f = kind, tuple(center), tuple(half), f
        self.shape = kind + "_box"
        self.n_arc = n_arc
        self.n_flat = tuple(n_flat)

    def params(self):
        d = {"shape": self.shape, "center": list(self.center), "half_extents": list(self.half)}
        d["fillet" if self.kind == "rounded" else "chamfer"] = self.f
        return d

    def inner(self):
        return tuple(h - self.f for h in self.half)

    def mesh(self):
        knots = [box_knots(self.half[a], self.f, self.n_arc, self.n_flat[a], self.kind)
                 for a in range(3)]
        N = [len(k) - 1 for k in knots]
        index = {}
        verts = []

        def vid(ijk):
            if ijk not in index:
                w = [knots[a][ijk[a]][1] for a in range(3)]
                if self.kind == "rounded":
                    s = math.sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
                else:
                    s = abs(w[0]) + abs(w[1]) + abs(w[2])
                p = tuple(knots[a][ijk[a]][0] + self.f * w[a] / s + self.center[a]
                          for a in range(3))
                index[ijk] = len(verts)
                verts.append(p)
            return index[ijk]

        tris = []
        for a in range(3):
            b, c = (a + 1) % 3, (a + 2) % 3
            for side in (0, N[a]):
                for ib in range(N[b]):
                    for ic in range(N[c]):
                        quad = []
                        for db, dc in ((0, 0), (1, 0), (1, 1), (0, 1)):
                            ijk = [0, 0, 0]
                            ijk[a], ijk[b], ijk[c] = side, ib + db, ic + dc
                            quad.append(vid(tuple(ijk)))
                        if side == 0:
                            quad.reverse()
                        tris.append((quad[0], quad[1], quad[2]))
                        tris.append((quad[0], quad[2], quad[3]))
        return verts, tris

    def surface_error(self, p):
        q = [abs(p[a] - self.center[a]) for a in range(3)]
        if self.kind == "rounded":
            d = math.sqrt(sum(max(q[a] - (self.half[a] - self.f), 0.0) ** 2 for a in range(3)))
            return abs(d - self.f)
        h, c = self.half, self.f
        g = [q[0] - h[0], q[1] - h[1], q[2] - h[2],
             (q[0] + q[1] - (h[0] + h[1] - c)) / math.sqrt(2.0),
             (q[1] + q[2] - (h[1] + h[2] - c)) / math.sqrt(2.0),
             (q[2] + q[0] - (h[2] + h[0] - c)) / math.sqrt(2.0),
             (q[0] + q[1] + q[2] - (h[0] + h[1] + h[2] - 2.0 * c)) / math.sqrt(3.0)]
        return abs(max(g))

    def ssch(self):
        i = self.inner()
        pts = []
        for sx in (-1.0, 1.0):
            for sy in (-1.0, 1.0):
                for sz in (-1.0, 1.0):
                    pts.append((self.center[0] + sx * i[0], self.center[1] + sy * i[1],
                                self.center[2] + sz * i[2]))
        return pts, self.f

    def ssch_error(self, p):
        i = self.inner()
        d = math.sqrt(sum(max(abs(p[a] - self.center[a]) - i[a], 0.0) ** 2 for a in range(3)))
        return d - self.f


def rbox(center, half, f, n_arc, n_flat):
    return LatticeBox("rounded", center, half, f, n_arc, n_flat)


def cbox(center, half, c, n_arc, n_flat):
    return LatticeBox("chamfered", center, half, c, n_arc, n_flat)


def rcyl(axis, center, R, L, f, **kw):
    return RoundedCylinder(axis, center, R, L, f, **kw)


# --------------------------------------------------------------------------------------------
# meshes: checks, mass properties, writers


def check_closed(name, verts, tris):
    """Closed 2-manifold, consistently oriented, no degenerate triangles."""
    edges = {}
    for t in tris:
        assert len(set(t)) == 3, (name, t)
        n = cross(sub(verts[t[1]], verts[t[0]]), sub(verts[t[2]], verts[t[0]]))
        assert norm(n) > 1e-12, (name, "degenerate triangle", t)
        for k in range(3):
            e = (t[k], t[(k + 1) % 3])
            assert e not in edges, (name, "edge used twice in one direction", e)
            edges[e] = 1
    for (a, b) in edges:
        assert (b, a) in edges, (name, "open edge", (a, b))


def mass_properties(verts, tris):
    """Volume, centroid and inertia about the centroid (unit density), Eberly's method."""
    intg = [0.0] * 10  # 1, x, y, z, x2, y2, z2, xy, yz, zx

    def sub_expr(w0, w1, w2):
        t0 = w0 + w1
        f1 = t0 + w2
        t1 = w0 * w0
        t2 = t1 + w1 * t0
        f2 = t2 + w2 * f1
        f3 = w0 * t1 + w1 * t2 + w2 * f2
        g0 = f2 + w0 * (f1 + w0)
        g1 = f2 + w1 * (f1 + w1)
        g2 = f2 + w2 * (f1 + w2)
        return f1, f2, f3, g0, g1, g2

    for t in tris:
        p0, p1, p2 = verts[t[0]], verts[t[1]], verts[t[2]]
        d = cross(sub(p1, p0), sub(p2, p0))
        fx = sub_expr(p0[0], p1[0], p2[0])
        fy = sub_expr(p0[1], p1[1], p2[1])
        fz = sub_expr(p0[2], p1[2], p2[2])
        intg[0] += d[0] * fx[0]
        intg[1] += d[0] * fx[1]
        intg[2] += d[1] * fy[1]
        intg[3] += d[2] * fz[1]
        intg[4] += d[0] * fx[2]
        intg[5] += d[1] * fy[2]
        intg[6] += d[2] * fz[2]
        intg[7] += d[0] * (p0[1] * fx[3] + p1[1] * fx[4] + p2[1] * fx[5])
        intg[8] += d[1] * (p0[2] * fy[3] + p1[2] * fy[4] + p2[2] * fy[5])
        intg[9] += d[2] * (p0[0] * fz[3] + p1[0] * fz[4] + p2[0] * fz[5])
    mult = [1 / 6, 1 / 24, 1 / 24, 1 / 24, 1 / 60, 1 / 60, 1 / 60, 1 / 120, 1 / 120, 1 / 120]
    intg = [intg[i] * mult[i] for i in range(10)]
    vol = intg[0]
    cm = (intg[1] / vol, intg[2] / vol, intg[3] / vol)
    ixx = intg[5] + intg[6] - vol * (cm[1] ** 2 + cm[2] ** 2)
    iyy = intg[4] + intg[6] - vol * (cm[2] ** 2 + cm[0] ** 2)
    izz = intg[4] + intg[5] - vol * (cm[0] ** 2 + cm[1] ** 2)
    ixy = -(intg[7] - vol * cm[0] * cm[1])
    iyz = -(intg[8] - vol * cm[1] * cm[2])
    ixz = -(intg[9] - vol * cm[2] * cm[0])
    return vol, cm, (ixx, ixy, ixz, iyy, iyz, izz)


def obj_coord(x):
    s = "%.7f" % x
    return "0.0000000" if s == "-0.0000000" else s


def mesh_bytes(fmt, name, verts, tris):
    if fmt == "obj":
        lines = ["# %s: generated by scripts/generate_humanoid.py (units: m)" % name,
                 "o %s" % name]
        lines += ["v %s %s %s" % tuple(obj_coord(c) for c in v) for v in verts]
        lines += ["f %d %d %d" % (t[0] + 1, t[1] + 1, t[2] + 1) for t in tris]
        return ("\n".join(lines) + "\n").encode("ascii")
    header = ("ssch humanoid mesh %s, generated by scripts/generate_humanoid.py, units m"
              % name).encode("ascii")
    assert not header.startswith(b"solid") and len(header) <= 80
    out = [header.ljust(80, b" "), struct.pack("<I", len(tris))]
    for t in tris:
        p = [verts[i] for i in t]
        n = cross(sub(p[1], p[0]), sub(p[2], p[0]))
        n = scale(n, 1.0 / norm(n))
        out.append(struct.pack("<12fH", *n, *p[0], *p[1], *p[2], 0))
    return b"".join(out)


def stored_coords(fmt, verts):
    """The coordinates as a reader of the file sees them."""
    if fmt == "obj":
        return [tuple(float(obj_coord(c)) for c in v) for v in verts]
    return [struct.unpack("<3f", struct.pack("<3f", *v)) for v in verts]


# --------------------------------------------------------------------------------------------
# the robot

# Mesh files: name -> (format, pieces). Pieces are in the link's own frame.
MESHES = {
    "base": ("obj", [cbox((-0.02, 0.0, -0.08), (0.19, 0.15, 0.08), 0.02, 3, (22, 18, 8))]),
    "torso0": ("stl", [rcyl("z", (0.0, 0.0, 0.055), 0.12, 0.10, 0.03,
                            n_theta=80, n_disc=4, n_fillet=9, n_side=3)]),
    "torso1": ("obj", [rcyl("y", (0.0, 0.0, 0.0), 0.08, 0.22, 0.06,
                            n_theta=64, n_disc=2, n_fillet=6, n_side=3),
                       rcyl("z", (0.0, 0.0, 0.11), 0.08, 0.26, 0.04,
                            n_theta=64, n_disc=2, n_fillet=6, n_side=4)]),
    "torso2": ("stl", [rcyl("y", (0.0, 0.0, 0.0), 0.075, 0.21, 0.055,
                            n_theta=64, n_disc=2, n_fillet=6, n_side=3),
                       rcyl("z", (0.0, 0.0, 0.10), 0.075, 0.24, 0.04,
                            n_theta=64, n_disc=2, n_fillet=6, n_side=4)]),
    "torso3": ("obj", [rbox((0.0, 0.0, 0.13), (0.10, 0.15, 0.14), 0.04, 6, (4, 8, 8))]),
    "backpack": ("obj", [cbox((0.0, 0.0, 0.0), (0.045, 0.12, 0.11), 0.015, 2, (4, 12, 10))]),
    "shoulder": ("stl", [rcyl("y", (0.0, 0.0, 0.0), 0.065, 0.09, 0.03,
                              n_theta=40, n_disc=2, n_fillet=5, n_side=2)]),
    "arm0": ("stl", [rcyl("y", (0.0, 0.0, 0.0), 0.06, 0.08, 0.03,
                          n_theta=40, n_disc=2, n_fillet=5, n_side=2)]),
    "arm1": ("stl", [rcyl("x", (0.0, 0.0, 0.0), 0.06, 0.13, 0.035,
                          n_theta=40, n_disc=2, n_fillet=6, n_side=2),
                     rcyl("z", (0.0, 0.0, -0.075), 0.06, 0.15, 0.03,
                          n_theta=40, n_disc=2, n_fillet=6, n_side=3)]),
    "arm2": ("obj", [rcyl("z", (0.0, 0.0, -0.07), 0.06, 0.16, 0.02,
                          n_theta=64, n_disc=2, n_fillet=6, n_side=6),
                     rcyl("y", (0.0, 0.0, -0.18), 0.055, 0.13, 0.03,
                          n_theta=64, n_disc=2, n_fillet=6, n_side=3)]),
    "arm3": ("stl", [rcyl("z", (0.0, 0.0, -0.055), 0.055, 0.17, 0.04,
                          n_theta=48, n_disc=2, n_fillet=7, n_side=4)]),
    "arm4": ("obj", [rcyl("z", (0.0, 0.0, -0.075), 0.05, 0.17, 0.02,
                          n_theta=64, n_disc=2, n_fillet=6, n_side=6),
                     rcyl("y", (0.0, 0.0, -0.18), 0.05, 0.11, 0.03,
                          n_theta=64, n_disc=2, n_fillet=6, n_side=3)]),
    "arm5": ("stl", [rcyl("z", (0.0, 0.0, -0.03), 0.045, 0.10, 0.03,
                          n_theta=36, n_disc=2, n_fillet=5, n_side=2)]),
    "arm6": ("stl", [rcyl("z", (0.0, 0.0, -0.025), 0.04, 0.05, 0.02,
                          n_theta=36, n_disc=2, n_fillet=4, n_side=2)]),
    "hand": ("obj", [cbox((0.0, 0.0, -0.075), (0.03, 0.05, 0.075), 0.012, 2, (4, 8, 12))]),
    "neck": ("stl", [rcyl("z", (0.0, 0.0, 0.03), 0.045, 0.07, 0.015,
                          n_theta=36, n_disc=2, n_fillet=5, n_side=2)]),
    "head": ("obj", [rbox((0.02, 0.0, 0.10), (0.105, 0.105, 0.105), 0.045, 7, (6, 6, 6))]),
}

# Links: name -> mesh. The root link is `base`.
LINK_MESH = {"base": "base", "torso0": "torso0", "torso1": "torso1", "torso2": "torso2",
             "torso3": "torso3", "backpack": "backpack", "lShoulder": "shoulder",
             "rShoulder": "shoulder", "lHand": "hand", "rHand": "hand", "neck0": "neck",
             "neck1": "head"}
for _side in "lr":
    for _i in range(7):
        LINK_MESH["%sArm%d" % (_side, _i)] = "arm%d" % _i

# Left arm: (origin xyz in the parent link, axis, lower, upper, velocity, effort).
LEFT_ARM = [
    ((0.0, 0.05, 0.0), (0.0, 1.0, 0.0), -2.9, 2.9, 1.9, 176.0),   # shoulder pitch
    ((0.0, 0.045, 0.0), (1.0, 0.0, 0.0), -2.0, 2.0, 1.9, 176.0),  # shoulder roll
    ((0.0, 0.0, -0.12), (0.0, 0.0, 1.0), -2.9, 2.9, 2.2, 100.0),  # upper-arm roll
    ((0.0, 0.0, -0.18), (0.0, 1.0, 0.0), -2.0, 2.0, 2.2, 100.0),  # elbow
    ((0.0, 0.0, -0.12), (0.0, 0.0, 1.0), -2.9, 2.9, 2.8, 100.0),  # forearm roll
    ((0.0, 0.0, -0.18), (0.0, 1.0, 0.0), -2.0, 2.0, 3.0, 30.0),   # wrist pitch
    ((0.0, 0.0, -0.08), (0.0, 0.0, 1.0), -2.9, 2.9, 3.0, 30.0),   # flange roll
]


def mirror(v):
    return (v[0], -v[1], v[2])


def mirror_axis(a):
    """Axis of the mirrored joint, -M a: equal joint values give mirror-image motions."""
    return (-a[0], a[1], -a[2])


def clean(v):
    """Turns -0.0 into 0.0."""
    return tuple(x + 0.0 for x in v)


def build_joints():
    """URDF joints in tree order: dicts with name, type, parent, child, xyz, rpy, ..."""
    J = []

    def rev(name, parent, xyz, axis, lower, upper, vel, effort, sweep, mimic=None):
        J.append({"name": name, "type": "revolute", "parent": parent, "child": name,
                  "xyz": clean(xyz), "rpy": (0.0, 0.0, 0.0), "axis": clean(axis),
                  "lower": lower, "upper": upper, "velocity": vel, "effort": effort,
                  "sweep": sweep, "mimic": mimic})

    def fixed(name, parent, xyz):
        J.append({"name": name, "type": "fixed", "parent": parent, "child": name,
                  "xyz": clean(xyz), "rpy": (0.0, 0.0, 0.0)})

    # Sweeps: circ2 on the first three joints of every limb, circ1 on the torso and beyond the
    # third limb joint. DESIGN.md's default (the paper's choice for Justin) would also put circ2
    # on the four torso joints; measured on hands-approach.csv that multiplies the swept points
    # by 5 (14,460 instead of 2,752) for the same first brake (1.75 s, plain algorithm), and the
    # real-time cycle by 3, so the sample model records circ1 there.
    rev("torso0", "base", (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), -1.6, 1.6, 1.5, 300.0, "circ1")
    rev("torso1", "torso0", (0.0, 0.0, 0.12), (0.0, 1.0, 0.0), -0.4, 1.2, 1.5, 300.0, "circ1")
    rev("torso2", "torso1", (0.0, 0.0, 0.22), (0.0, 1.0, 0.0), -1.2, 0.4, 1.5, 300.0, "circ1",
        {"joint": "torso1", "multiplier": -1.0, "offset": 0.0})
    rev("torso3", "torso2", (0.0, 0.0, 0.20), (0.0, 1.0, 0.0), -0.5, 0.8, 1.5, 200.0, "circ1")
    fixed("backpack", "torso3", (-0.155, 0.0, 0.13))
    for side, m in (("l", False), ("r", True)):
        fixed(side + "Shoulder", "torso3", mirror((0.0, 0.13, 0.20)) if m else (0.0, 0.13, 0.20))
        parent = side + "Shoulder"
        for i, (xyz, axis, lo, up, vel, eff) in enumerate(LEFT_ARM):
            name = "%sArm%d" % (side, i)
            rev(name, parent, mirror(xyz) if m else xyz, mirror_axis(axis) if m else axis,
                lo, up, vel, eff, "circ2" if i <= 2 else "circ1")
            parent = name
        fixed(side + "Hand", parent, (0.0, 0.0, -0.05))
    rev("neck0", "torso3", (0.0, 0.0, 0.28), (0.0, 0.0, 1.0), -1.6, 1.6, 2.0, 20.0, "circ2")
    rev("neck1", "neck0", (0.0, 0.0, 0.07), (0.0, 1.0, 0.0), -0.6, 0.8, 2.0, 20.0, "circ2")
    return J


LINK_ORDER = ["base", "torso0", "torso1", "torso2", "torso3", "lShoulder", "rShoulder",
              "lArm0", "lArm1", "lArm2", "lArm3", "lArm4", "lArm5", "lArm6",
              "rArm0", "rArm1", "rArm2", "rArm3", "rArm4", "rArm5", "rArm6",
              "lHand", "rHand", "neck0", "neck1", "backpack"]


def fmt(x):
    return repr(float(x) + 0.0)


def fmt3(v):
    return " ".join(fmt(x) for x in v)


def urdf_text(joints, mass_props):
    out = ['<?xml version="1.0"?>',
           "<!-- Justin-like upper-body humanoid; generated by scripts/generate_humanoid.py,",
           "     do not edit. Units m, kg, rad, s. Mesh paths are relative to this file. -->",
           '<robot name="humanoid">']
    for link in LINK_ORDER:
        mesh = LINK_MESH[link]
        fname = "meshes/%s.%s" % (mesh, MESHES[mesh][0])
        vol, cm, inertia = mass_props[mesh]
        m = vol * DENSITY
        out.append('  <link name="%s">' % link)
        out.append("    <inertial>")
        out.append('      <origin xyz="%s" rpy="0 0 0"/>'
                   % " ".join("%.6g" % (c if abs(c) > 1e-12 else 0.0) for c in cm))
        out.append('      <mass value="%.6g"/>' % m)
        out.append('      <inertia ixx="%.6g" ixy="%.6g" ixz="%.6g" iyy="%.6g" iyz="%.6g" '
                   'izz="%.6g"/>' % tuple(DENSITY * (c if abs(c) > 1e-15 else 0.0)
                                          for c in inertia))
        out.append("    </inertial>")
        for tag in ("visual", "collision"):
            out.append("    <%s>" % tag)
            out.append('      <origin xyz="0 0 0" rpy="0 0 0"/>')
            out.append('      <geometry><mesh filename="%s"/></geometry>' % fname)
            out.append("    </%s>" % tag)
        out.append("  </link>")
    for j in joints:
        out.append('  <joint name="%s" type="%s">' % (j["name"], j["type"]))
        out.append('    <parent link="%s"/>' % j["parent"])
        out.append('    <child link="%s"/>' % j["child"])
        out.append('    <origin xyz="%s" rpy="%s"/>' % (fmt3(j["xyz"]), fmt3(j["rpy"])))
        if j["type"] != "fixed":
            out.append('    <axis xyz="%s"/>' % fmt3(j["axis"]))
            out.append('    <limit lower="%s" upper="%s" effort="%s" velocity="%s"/>'
                       % (fmt(j["lower"]), fmt(j["upper"]), fmt(j["effort"]),
                          fmt(j["velocity"])))
            if j["mimic"]:
                mm = j["mimic"]
                out.append('    <mimic joint="%s" multiplier="%s" offset="%s"/>'
                           % (mm["joint"], fmt(mm["multiplier"]), fmt(mm["offset"])))
        out.append("  </joint>")
    out.append("</robot>")
    return "\n".join(out) + "\n"


# --------------------------------------------------------------------------------------------
# GJK distance of two point hulls, with a certified lower bound


def _solve(a, b):
    """Gaussian elimination with partial pivoting; None if singular."""
    n = len(b)
    m = [list(a[i]) + [b[i]] for i in range(n)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        if abs(m[p][c]) < 1e-18:
            return None
        m[c], m[p] = m[p], m[c]
        for r in range(n):
            if r != c:
                k = m[r][c] / m[c][c]
                for cc in range(c, n + 1):
                    m[r][cc] -= k * m[c][cc]
    return [m[i][n] / m[i][i] for i in range(n)]


def _closest_on_simplex(W):
    best = None
    n = len(W)
    for mask in range(1, 1 << n):
        sub_ = [W[i] for i in range(n) if mask >> i & 1]
        y0 = sub_[0]
        E = [sub(y, y0) for y in sub_[1:]]
        if E:
            mu = _solve([[dot(e1, e2) for e2 in E] for e1 in E], [-dot(e, y0) for e in E])
            if mu is None:
                continue
            lam = [1.0 - sum(mu)] + mu
            if min(lam) < -1e-12:
                continue
            p = y0
            for e, u in zip(E, mu):
                p = add(p, scale(e, u))
        else:
            p = y0
        d = dot(p, p)
        if best is None or d < best[0]:
            best = (d, p, sub_)
    return best[1], best[2]


def hull_distance(P, Q):
    """(upper, lower) bounds on the distance of conv P and conv Q; lower is certified."""
    def support(v):  # point of P - Q minimising . v
        p = min(P, key=lambda x: dot(x, v))
        q = max(Q, key=lambda x: dot(x, v))
        return sub(p, q)

    v = sub(P[0], Q[0])
    W = [v]
    lower = 0.0
    for _ in range(100):
        nv = norm(v)
        if nv < 1e-13:
            return 0.0, 0.0
        w = support(v)
        lower = max(lower, dot(v, w) / nv)
        if nv - lower <= 1e-12:
            break
        W.append(w)
        v, W = _closest_on_simplex(W)
        if len(W) == 4:
            return 0.0, 0.0
    return norm(v), lower


# --------------------------------------------------------------------------------------------
# model


def compose_frames(joints):
    """Model frames and the mapping link -> (frame, pose of the link in the frame)."""
    link_frame = {"base": ("base", Pose())}
    frames = [{"name": "base"}]
    for j in joints:
        pframe, ppose = link_frame[j["parent"]]
        pose = ppose.compose(Pose.from_origin(j["xyz"], j["rpy"]))
        if j["type"] == "fixed":
            link_frame[j["child"]] = (pframe, pose)
            continue
        assert pose.rot is IDENTITY, "non-trivial rotations would need rpy extraction"
        frames.append({
            "name": j["child"], "parent": pframe,
            "origin": {"xyz": list(clean(pose.trans)), "rpy": [0.0, 0.0, 0.0]},
            "joint": {"name": j["name"], "type": j["type"], "axis": list(j["axis"]),
                      "lower": j["lower"], "upper": j["upper"], "velocity": j["velocity"],
                      "acceleration": 20, "deceleration": 20, "uncertainty": 0.0,
                      "sweep": j["sweep"], "mimic": j["mimic"]}})
        link_frame[j["child"]] = (j["child"], Pose())
    return frames, link_frame


def body_ssch(mesh_name, pose):
    pts, r = [], 0.0
    for piece in MESHES[mesh_name][1]:
        pp, pr = piece.ssch()
        for p in pp:
            p = clean(round(c, 12) for c in pose.apply(p))
            if p not in pts:
                pts.append(p)
        r = max(r, pr)
    return pts, r + RADIUS_MARGIN


def forward_kinematics(frames, q):
    """Pose of every frame in the base frame; q maps joint name -> value (mimics resolved)."""
    world = {}
    for fr in frames:
        if "parent" not in fr:
            world[fr["name"]] = Pose()
            continue
        j = fr["joint"]
        val = q.get(j["name"], 0.0)
        if j["mimic"]:
            mm = j["mimic"]
            val = mm["multiplier"] * q.get(mm["joint"], 0.0) + mm["offset"]
        local = Pose.from_origin(fr["origin"]["xyz"], fr["origin"]["rpy"]).compose(
            Pose(axis_angle_matrix(j["axis"], val)))
        world[fr["name"]] = world[fr["parent"]].compose(local)
    return world


def adjacent_frames(frames):
    parent = {fr["name"]: fr.get("parent") for fr in frames}
    return lambda a, b: a == b or parent[a] == b or parent[b] == a


def pair_distances(frames, bodies, q, pairs):
    world = forward_kinematics(frames, q)
    res = {}
    for a, b in pairs:
        A, B = bodies[a], bodies[b]
        P = [world[A["frame"]].apply(tuple(p)) for p in A["points"]]
        Q = [world[B["frame"]].apply(tuple(p)) for p in B["points"]]
        up, lo = hull_distance(P, Q)
        res[(a, b)] = (up - A["radius"] - B["radius"], lo - A["radius"] - B["radius"])
    return res


def arm_q(values):
    q = {}
    for side in "lr":
        for i, v in enumerate(values):
            q["%sArm%d" % (side, i)] = v
    return q


def hand_mesh_distance(frames, link_frame, mesh_cache, q):
    world = forward_kinematics(frames, q)
    pts = []
    for link in ("lHand", "rHand"):
        frame, pose = link_frame[link]
        T = world[frame].compose(pose)
        pts.append([T.apply(v) for v in mesh_cache["hand"][0]])
    return hull_distance(pts[0], pts[1])


def check_hand_configurations(frames, link_frame, mesh_cache, bodies, checked_pairs):
    apart = hand_mesh_distance(frames, link_frame, mesh_cache, arm_q(HANDS_APART))
    clash = hand_mesh_distance(frames, link_frame, mesh_cache, arm_q(HANDS_CLASH))
    assert 0.04 <= apart[1] and apart[0] <= 0.06, ("HANDS_APART", apart)
    assert clash[0] == 0.0, ("HANDS_CLASH", clash)
    d = pair_distances(frames, bodies, arm_q(HANDS_APART), checked_pairs)
    worst = min(((k, v) for k, v in d.items() if k != ("lHand", "rHand")), key=lambda kv: kv[1][1])
    assert worst[1][1] > 0.0, ("HANDS_APART has a colliding pair", worst)
    ssch_hands = d[("lHand", "rHand")]
    return apart[0], ssch_hands[0], worst


# --------------------------------------------------------------------------------------------
# output


def write_file(path, data):
    if isinstance(data, str):
        data = data.encode("utf-8")
    with open(path, "wb") as f:
        f.write(data)
    return len(data)


def main():
    os.makedirs(os.path.join(OUT, "meshes"), exist_ok=True)
    sizes = {}

    # meshes
    mesh_cache, mass_props = {}, {}
    for name, (fmt_, pieces) in MESHES.items():
        verts, tris = [], []
        for piece in pieces:
            v, t = piece.mesh()
            check_closed(name, v, t)
            for p in v:
                assert piece.surface_error(p) < 1e-12, (name, "vertex off the surface", p)
            pvol = mass_properties(v, t)[0]
            assert pvol > 0.0, (name, "inward oriented piece")
            base = len(verts)
            verts += v
            tris += [(a + base, b + base, c + base) for a, b, c in t]
        stored = stored_coords(fmt_, verts)
        assert len(set(stored)) == len(stored), (name, "vertices coincide in the file")
        mesh_cache[name] = (stored, tris)
        mass_props[name] = mass_properties(verts, tris)
        fname = "%s.%s" % (name, fmt_)
        sizes["meshes/" + fname] = write_file(os.path.join(OUT, "meshes", fname),
                                              mesh_bytes(fmt_, name, verts, tris))

    # kinematics
    joints = build_joints()
    assert sum(1 for j in joints if j["type"] != "fixed") == 20
    sizes["humanoid.urdf"] = write_file(os.path.join(OUT, "humanoid.urdf"),
                                        urdf_text(joints, mass_props))
    frames, link_frame = compose_frames(joints)

    # bodies
    bodies = {}
    body_list = []
    for link in LINK_ORDER:
        mesh = LINK_MESH[link]
        frame, pose = link_frame[link]
        pts, r = body_ssch(mesh, pose)
        stored = mesh_cache[mesh][0]
        # containment of the stored mesh in the body (per piece analytically, then pooled)
        worst = -1.0
        for v in stored:
            e = min(piece.ssch_error(v) for piece in MESHES[mesh][1])
            worst = max(worst, e)
        assert worst <= RADIUS_MARGIN * 0.5, (link, "mesh leaves its SSCH", worst)
        pieces = MESHES[mesh][1]
        shapes = []
        for piece in pieces:
            if piece.shape not in shapes:
                shapes.append(piece.shape)
        fit = {"source": "meshes/%s.%s" % (mesh, MESHES[mesh][0]), "shape": "+".join(shapes),
               "vertices": len(stored),
               "volume": mass_props[mesh][0],
               "mesh_origin": {"xyz": list(clean(pose.trans)), "rpy": [0.0, 0.0, 0.0]},
               "pieces": [p.params() for p in pieces]}
        body = {"name": link, "frame": frame, "radius": r, "points": [list(p) for p in pts],
                "fit": fit}
        bodies[link] = body
        body_list.append(body)
    assert len(body_list) == 26

    # ignore pairs
    adjacent = adjacent_frames(frames)
    ignore, checked = [], []
    for i, a in enumerate(LINK_ORDER):
        for b in LINK_ORDER[i + 1:]:
            if adjacent(bodies[a]["frame"], bodies[b]["frame"]):
                ignore.append([a, b, "adjacent links"])
            else:
                checked.append((a, b))
    zero = pair_distances(frames, bodies, {}, checked)
    overlaps = []
    remaining = []
    for a, b in checked:
        if zero[(a, b)][1] <= 1e-9:
            ignore.append([a, b, "overlap at zero configuration"])
            overlaps.append((a, b, zero[(a, b)][0]))
        else:
            remaining.append((a, b))


    apart, apart_ssch, worst = check_hand_configurations(frames, link_frame, mesh_cache, bodies,
                                                         remaining)

    # summary
    print("data/humanoid: %d frames, %d joints (%d mimic), %d bodies, %d SSCH points"
          % (len(frames), len(frames) - 1, sum(1 for f in frames[1:] if f["joint"]["mimic"]),
             len(body_list), sum(len(b["points"]) for b in body_list)))
    print("%-10s %-9s %7s %6s %8s  %s" % ("body", "frame", "radius", "points", "vertices",
                                          "mesh"))
    for b in body_list:
        print("%-10s %-9s %7.4f %6d %8d  %s" % (b["name"], b["frame"], b["radius"],
                                                len(b["points"]), b["fit"]["vertices"],
                                                b["fit"]["source"]))
    print("ignore pairs: %d adjacent, %d overlapping at zero configuration:"
          % (len(ignore) - len(overlaps), len(overlaps)))
    for a, b, d in overlaps:
        print("  %s - %s (SSCH distance %.4f)" % (a, b, d))
    print("HANDS_APART: hand meshes %.4f m apart (SSCHs %.4f m); closest other pair %s-%s %.4f m"
          % (apart, apart_ssch, worst[0][0], worst[0][1], worst[1][0]))
    print("HANDS_CLASH: hand meshes intersect")
    total = 0
    for path, n in sorted(sizes.items()):
        total += n
    print("files: %d, %d bytes in total" % (len(sizes), total))
    return 0


if __name__ == "__main__":
    sys.exit(main())
