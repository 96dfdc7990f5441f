#!/usr/bin/env python3
"""Turn an `x y z r` packing (metres, one particle a row, '#' comments) into a
LAMMPS data file for `atom_style hybrid sphere bond`, bonding every pair with
centre distance <= 1.01*(r1 + r2) (the rule of `frostrock bench dem --packing`).

Plain harmonic bonds have one rest length per bond type, so rest lengths are
binned into NTYPES types (bin width = range/NTYPES; the prestress this leaves
is below 0.5 % of the bond length range and does not change the cost per step).

usage: make_lammps_data.py PACKING OUT.data [density=2600] [ntypes=200]
prints: particles bonds r0_min r0_max (for the input script's bond_coeff lines)
"""
import math
import sys
from collections import defaultdict

FACTOR = 1.01


def read_packing(path):
    pts = []
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if line:
                x, y, z, r = (float(v) for v in line.split())
                pts.append((x, y, z, r))
    return pts


def bonds_of(pts):
    rmax = max(p[3] for p in pts)
    h = 2.0 * FACTOR * rmax
    cells = defaultdict(list)
    for i, (x, y, z, _) in enumerate(pts):
        cells[(int(math.floor(x / h)), int(math.floor(y / h)), int(math.floor(z / h)))].append(i)
    out = []
    for i, (x, y, z, r) in enumerate(pts):
        cx, cy, cz = int(math.floor(x / h)), int(math.floor(y / h)), int(math.floor(z / h))
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for j in cells.get((cx + dx, cy + dy, cz + dz), ()):
                        if j <= i:
                            continue
                        xj, yj, zj, rj = pts[j]
                        d = math.sqrt((xj - x) ** 2 + (yj - y) ** 2 + (zj - z) ** 2)
                        if d <= FACTOR * (r + rj):
                            out.append((i, j, d))
    return out


def main():
    src, dst = sys.argv[1], sys.argv[2]
    rho = float(sys.argv[3]) if len(sys.argv) > 3 else 2600.0
    ntypes = int(sys.argv[4]) if len(sys.argv) > 4 else 200
    pts = read_packing(src)
    bonds = bonds_of(pts)
    d0 = min(b[2] for b in bonds)
    d1 = max(b[2] for b in bonds)
    w = (d1 - d0) / ntypes or 1.0
    lo = [min(p[k] - p[3] for p in pts) - 0.01 for k in range(3)]
    hi = [max(p[k] + p[3] for p in pts) + 0.01 for k in range(3)]
    with open(dst, "w") as f:
        f.write("frostrock packing %s\n\n" % src)
        f.write("%d atoms\n1 atom types\n%d bonds\n%d bond types\n" % (len(pts), len(bonds), ntypes))
        f.write("%d extra bond per atom\n\n" % 16)
        for k, a in enumerate("xyz"):
            f.write("%.9e %.9e %slo %shi\n" % (lo[k], hi[k], a, a))
        f.write("\nAtoms # hybrid sphere bond\n\n")
        for i, (x, y, z, r) in enumerate(pts):
            # id type x y z diameter density molecule-ID
            f.write("%d 1 %.9e %.9e %.9e %.9e %.6g 0\n" % (i + 1, x, y, z, 2 * r, rho))
        f.write("\nBonds\n\n")
        for k, (i, j, d) in enumerate(bonds):
            t = min(ntypes, int((d - d0) / w) + 1)
            f.write("%d %d %d %d\n" % (k + 1, t, i + 1, j + 1))
    # The centre of each bin is its rest length.
    with open(dst + ".bondcoeff", "w") as f:
        for t in range(1, ntypes + 1):
            f.write("bond_coeff %d ${kb} %.9e\n" % (t, d0 + (t - 0.5) * w))
    print(len(pts), len(bonds), d0, d1)


if __name__ == "__main__":
    main()
