#!/usr/bin/python3
"""Writes tube.stl: the immersed tube as a closed triangulated cylinder (ASCII
STL, metres) for the LIGGGHTS wall mesh (`fix tube all mesh/surface/stress
file tube.stl ...` in in.liggghts).

The cylinder: radius R, axis along y from y = 0 to y = LENGTH (the bed's whole
10 mm depth, as the fluid mesh's tube patch), centred at (XC, ZC) in x-z.
SEGMENTS facets around (a multiple of 4, so vertices lie at the extreme
points and the bounding box is exactly the cylinder's: the fluid checks the
tube patch against it), ROWS rows of facets along the axis (side triangles
of aspect ratio about 3 rather than 13), and both end caps as triangle fans,
so the surface is closed (every edge shared by two triangles) with outward
normals. The facets lie inside the circle by at most R (1 - cos(pi/SEGMENTS)).

Why the full depth, not slightly shorter: the DEM box of in.liggghts reaches
beyond the bed's walls on every side, so the mesh stays inside the box
(LIGGGHTS loses mesh elements on the box boundary once the mesh moves) while
its ends meet the front and back walls as the fluid's tube does; no particle
fits between a cap and the wall either way.

Usage: make_tube_stl.py [--out FILE]   (default: tube.stl next to this script)"""
import argparse
import math
import pathlib

XC, ZC, R = 0.044, 0.060, 0.012     # axis position (x, z) and radius [m]
LENGTH = 0.010                      # along y, from 0 [m]
SEGMENTS = 96                       # facets around: 0.785 mm each, sag 6.4 um
ROWS = 4                            # facets along the axis: 2.5 mm each


def triangles():
    ring = [(XC + R * math.cos(2 * math.pi * k / SEGMENTS), ZC + R * math.sin(2 * math.pi * k / SEGMENTS))
            for k in range(SEGMENTS)]
    ys = [LENGTH * j / ROWS for j in range(ROWS + 1)]

    def p(k, j):
        x, z = ring[k % SEGMENTS]
        return (x, ys[j], z)

    tris = []
    for j in range(ROWS):
        for k in range(SEGMENTS):
            # Counter-clockwise seen from outside (the angle turns from x to z, i.e.
            # about -y): the normal points away from the axis.
            tris.append((p(k, j), p(k + 1, j + 1), p(k + 1, j)))
            tris.append((p(k, j), p(k, j + 1), p(k + 1, j + 1)))
    front, back = (XC, 0.0, ZC), (XC, LENGTH, ZC)
    for k in range(SEGMENTS):
        tris.append((front, p(k, 0), p(k + 1, 0)))          # normal -y
        tris.append((back, p(k + 1, ROWS), p(k, ROWS)))     # normal +y
    return tris


def normal(t):
    a = [t[1][d] - t[0][d] for d in range(3)]
    b = [t[2][d] - t[0][d] for d in range(3)]
    n = (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
    m = math.sqrt(sum(c * c for c in n))
    return tuple(c / m for c in n)


def check_closed_outward(tris):
    """Every directed edge appears once and its reverse once (closed, consistently
    oriented), and the enclosed volume is positive (normals outward)."""
    edges = {}
    for t in tris:
        for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
            edges[(a, b)] = edges.get((a, b), 0) + 1
    bad = [e for e, c in edges.items() if c != 1 or edges.get((e[1], e[0]), 0) != 1]
    assert not bad, f"{len(bad)} edges not shared by exactly two consistently oriented triangles"
    volume = sum((t[0][0] * (t[1][1] * t[2][2] - t[1][2] * t[2][1]) - t[0][1] * (t[1][0] * t[2][2] - t[1][2] * t[2][0])
                  + t[0][2] * (t[1][0] * t[2][1] - t[1][1] * t[2][0])) / 6 for t in tris)
    assert volume > 0, "normals point inward"
    return volume


def main():
    here = pathlib.Path(__file__).absolute().parent
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default=str(here / "tube.stl"))
    args = parser.parse_args()
    tris = triangles()
    volume = check_closed_outward(tris)
    out = ["solid tube"]
    for t in tris:
        n = normal(t)
        out.append(f"  facet normal {n[0]:.9g} {n[1]:.9g} {n[2]:.9g}")
        out.append("    outer loop")
        out += [f"      vertex {v[0]:.9g} {v[1]:.9g} {v[2]:.9g}" for v in t]
        out.append("    endloop")
        out.append("  endfacet")
    out.append("endsolid tube")
    pathlib.Path(args.out).write_text("\n".join(out) + "\n")
    print(f"{args.out}: {len(tris)} triangles, closed, volume {volume:.6e} m3 "
          f"({volume / (math.pi * R * R * LENGTH):.5f} of the cylinder's)")


if __name__ == "__main__":
    main()
