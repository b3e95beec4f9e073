#!/usr/bin/env python3
"""Write the benchmark scene for LIGGGHTS 3.8 (Debian package `liggghts`): the settled 60-degree
paper bed (a Ratchet CSV: x,y,z,vx,vy,vz,diameter) as a data file, the channel (sidewalls, steps,
end walls, base) as an ASCII STL, and an input script with the same contact law as Ratchet
(hooke/stiffness, tangential no_history, limitForce on, per-type-pair damping for the target
restitution). Usage: make_scene.py settled.csv outdir [steps]"""
import math
import os
import sys

csv, out = sys.argv[1], sys.argv[2]
steps = int(sys.argv[3]) if len(sys.argv) > 3 else 20000
os.makedirs(out, exist_ok=True)

# Geometry of cases/paper/alpha60.prm.
lw, ls, n, alpha, height = 14.0, 25.115, 5, 60.0, 40.0
uw = lw + 2 * ls / math.tan(math.radians(alpha))
L = n * ls


def sawtooth(sign):
    p = [(sign * lw / 2, 0.0)]
    for k in range(1, n):
        p += [(sign * uw / 2, k * ls), (sign * lw / 2, k * ls)]
    p.append((sign * uw / 2, L))
    return p


left, right = sawtooth(-1), sawtooth(1)
loop = left + right[::-1]  # closed polygon: left up, far end wall, right down, near end wall
tris = []
for a, b in zip(loop, loop[1:] + loop[:1]):
    (ax, ay), (bx, by) = a, b
    if abs(ax - bx) + abs(ay - by) < 1e-12:
        continue
    p1, p2, p3, p4 = (ax, ay, 0), (bx, by, 0), (bx, by, height), (ax, ay, height)
    tris += [(p1, p2, p3), (p1, p3, p4)]
# Base: fan triangulation of each trapezium (convex pieces between steps).
for k in range(n):
    y0, y1 = k * ls, (k + 1) * ls
    q = [(-lw / 2, y0, 0), (lw / 2, y0, 0), (uw / 2, y1, 0), (-uw / 2, y1, 0)]
    tris += [(q[0], q[1], q[2]), (q[0], q[2], q[3])]
with open(os.path.join(out, "channel.stl"), "w") as f:
    f.write("solid channel\n")
    for t in tris:
        f.write(" facet normal 0 0 0\n  outer loop\n")
        for v in t:
            f.write("   vertex %.9g %.9g %.9g\n" % v)
        f.write("  endloop\n endfacet\n")
    f.write("endsolid channel\n")

grains = []
with open(csv) as f:
    next(f)
    for line in f:
        x, y, z, vx, vy, vz, d = map(float, line.split(","))
        grains.append((x, y, z, d))
with open(os.path.join(out, "grains.data"), "w") as f:
    f.write("LIGGGHTS data file: settled 60-degree bed\n\n%d atoms\n3 atom types\n\n" % len(grains))
    f.write("%.6f %.6f xlo xhi\n%.6f %.6f ylo yhi\n%.6f %.6f zlo zhi\n\nAtoms\n\n"
            % (-uw / 2 - 16, uw / 2 + 16, -1, L + 1, -1, height + 10))
    for i, (x, y, z, d) in enumerate(grains, 1):
        f.write("%d %d %.9g 1 %.17g %.17g %.17g\n" % (i, 1 if d < 1.2 else 2, d, x, y, z))

# Contact law: k_n = 1e6, e_n = 0.8 (c_n from m_eff), c_t = c_n, mu = 0.3. LIGGGHTS' gamman
# is per unit m_eff; the wall (type 3) pairs use m_eff = m of the grain.
e = 0.8
zeta = -math.log(e) / math.sqrt(math.pi ** 2 + math.log(e) ** 2)
m = {1: math.pi / 6, 2: math.pi * 1.4 ** 3 / 6}


def gamma(me):
    return 2 * zeta * math.sqrt(1e6 / me)  # c_n / m_eff


def meff(a, b):
    if a == 3 and b == 3:
        return m[1]  # wall-wall: never used
    if a == 3:
        return m[b]
    if b == 3:
        return m[a]
    return m[a] * m[b] / (m[a] + m[b])


pairs = " ".join("%.9g" % gamma(meff(a, b)) for a in (1, 2, 3) for b in (1, 2, 3))
omega = 2 * math.pi * 105 / 60 * math.sqrt(0.005 / 9.81)
dt = math.pi / math.sqrt(1e6 / (m[1] / 2) - (gamma(m[1] / 2) / 2) ** 2) / 50
with open(os.path.join(out, "in.bench"), "w") as f:
    f.write(f"""# Ratchet benchmark scene in LIGGGHTS: 60-degree channel, 6825 settled grains, 105 rpm
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
read_data grains.data
neighbor 0.15 bin
neigh_modify delay 0
fix m1 all property/global kn peratomtypepair 3 {" ".join(["1e6"] * 9)}
fix m2 all property/global kt peratomtypepair 3 {" ".join(["1e6"] * 9)}
fix m3 all property/global gamman peratomtypepair 3 {pairs}
fix m4 all property/global gammat peratomtypepair 3 {pairs}
fix m5 all property/global coefficientFriction peratomtypepair 3 {" ".join(["0.3"] * 9)}
pair_style gran model hooke/stiffness tangential no_history limitForce on
pair_coeff * *
timestep {dt:.10g}
fix gravi all gravity 1.0 vector 0.0 0.0 -1.0
fix channel all mesh/surface file channel.stl type 3
fix walls all wall/gran model hooke/stiffness tangential no_history mesh n_meshes 1 meshes channel limitForce on
fix shake all move/mesh mesh channel wiggle amplitude 14 0 0 period {2 * math.pi / omega:.10g}
fix integr all nve/sphere
# Grains start co-moving with the channel, as in Ratchet's channel frame (x = A sin wt).
velocity all set {14 * omega:.10g} 0 0
thermo 5000
run 1000
run {steps}
""")
print("scene written to", out, "dt", dt, "period", 2 * math.pi / omega)
