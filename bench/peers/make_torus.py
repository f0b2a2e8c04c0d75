#!/usr/bin/env python3
"""Write the reference torus of the performance issue as a Wavefront OBJ.

R = 1 (ring radius), r = 0.4 (tube radius), 500 segments around the ring (u) x 200
around the tube (v) = 100,000 vertices with exact normals `vn`, two triangles per quad
(200,000 triangles), wound counter-clockwise seen from outside. The torus lies in the
XY plane (axis +Z), as scenes/torus-200k.toml's camera (up +Z) expects.

    python3 bench/peers/make_torus.py bench/peers/scenes/torus-200k.obj

Options: --ring N, --tube N, --R, --r. Pure Python.
"""
import argparse
import math
import sys


def torus(ring=500, tube=200, big_r=1.0, small_r=0.4):
    """Yield (positions, normals, faces) lists; faces are 0-based vertex indices."""
    pos, nrm = [], []
    for i in range(ring):
        u = 2.0 * math.pi * i / ring
        cu, su = math.cos(u), math.sin(u)
        for j in range(tube):
            v = 2.0 * math.pi * j / tube
            cv, sv = math.cos(v), math.sin(v)
            w = big_r + small_r * cv
            pos.append((w * cu, w * su, small_r * sv))
            nrm.append((cv * cu, cv * su, sv))
    faces = []
    for i in range(ring):
        i1 = (i + 1) % ring
        for j in range(tube):
            j1 = (j + 1) % tube
            a, b = i * tube + j, i1 * tube + j
            c, d = i1 * tube + j1, i * tube + j1
            # d(u) x d(v) points outward, so (a, b, c) is counter-clockwise from outside.
            faces.append((a, b, c))
            faces.append((a, c, d))
    return pos, nrm, faces


def write_obj(path, ring=500, tube=200, big_r=1.0, small_r=0.4):
    pos, nrm, faces = torus(ring, tube, big_r, small_r)
    with open(path, "w", newline="\n") as f:
        f.write(f"# torus R={big_r} r={small_r}, {ring} x {tube} vertices, "
                f"{len(faces)} triangles, exact normals (bench/peers/make_torus.py)\n")
        f.write("".join("v %.9g %.9g %.9g\n" % p for p in pos))
        f.write("".join("vn %.9g %.9g %.9g\n" % n for n in nrm))
        f.write("".join("f %d//%d %d//%d %d//%d\n" % (a + 1, a + 1, b + 1, b + 1, c + 1, c + 1)
                        for a, b, c in faces))
    return len(pos), len(faces)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out", help="OBJ path to write")
    ap.add_argument("--ring", type=int, default=500, help="segments around the ring (500)")
    ap.add_argument("--tube", type=int, default=200, help="segments around the tube (200)")
    ap.add_argument("--R", dest="big_r", type=float, default=1.0, help="ring radius (1)")
    ap.add_argument("--r", dest="small_r", type=float, default=0.4, help="tube radius (0.4)")
    a = ap.parse_args(argv)
    nv, nf = write_obj(a.out, a.ring, a.tube, a.big_r, a.small_r)
    print(f"{a.out}: {nv} vertices, {nf} triangles", file=sys.stderr)


if __name__ == "__main__":
    main()
