#!/usr/bin/python3
"""Writes the blockMeshDict of the pseudo-2D bed with an immersed tube (paper
section 3.3): the bed [0, W] x [0, DEPTH] x [0, H] (x width, y depth, z up),
the tube a cylinder of radius R along y through the whole depth, centred at
(XC, ZC) in the x-z plane.

Layout in the x-z plane: a square of half size A around the tube, split at
its middle lines, so a 4 x 4 arrangement of blocks with x split at
0, XC - A, XC, XC + A, W and z at 0, ZC - A, ZC, ZC + A, H. The twelve outer
blocks are Cartesian. The four central ones are replaced by an O-grid of
eight blocks between the tube's circle (edges as arcs) and the square's half
faces: tangentially as many cells as the Cartesian block beside that half
face, radially N_RADIAL cells growing geometrically from FIRST_CELL at the
tube. The two radial edges of an O-grid block differ in length (mid-face
and corner), so each gets its own grading for the same first cell. Every
block is extruded over the depth with N_DEPTH cells.

Why this shape: pfcFluidFoam's moving-body mesh (pfcBodyStretch,
docs/moving-body-mesh.md) moves the tube's box grown by `rigidMargin` rigidly
and stretches the cells between it and the walls per coordinate. With
rigidMargin = A - R the rigid box is the square, so the O-grid moves undeformed
and only the Cartesian blocks, which stay orthogonal, squeeze or stretch.

Patches: inlet (z = 0), outlet (z = H), sideWalls (x = 0 and W), frontBack
(y = 0 and DEPTH), tube (the cylinder).

The vertex numbering, the patch sorting and the writer are
cases/common/blockmesh.py's (mesh/blockmesh.py links to it).

Usage: make_blockmesh.py [--out FILE] [--refine F]
  --out     default: fluid/system/blockMeshDict next to this folder
  --refine  multiplies the cells along the square's half faces, across the
            side blocks, below and above the square by F (rounded): a finer
            mesh in the x-z plane for a convergence study; the depth's cells
            and the O-grid's radial cells stay as they are"""
import argparse
import math
import pathlib
import sys

try:
    import blockmesh   # mesh/blockmesh.py, a link to cases/common/blockmesh.py: Python looks in this script's folder
except ModuleNotFoundError as e:
    sys.exit(f"{__file__}: {e}: put cases/common/blockmesh.py (or a link to it) in {sys.path[0]}")

W, DEPTH, H = 0.088, 0.010, 0.200      # bed width (x), depth (y), height (z) [m]
XC, ZC, R = 0.044, 0.060, 0.012        # tube centre (x, z) and radius [m]
A = 0.016                              # half size of the square around the tube (4/3 R) [m]
N_HALF = 5                             # cells along a half face of the square (3.2 mm)
N_SIDE = 8                             # cells across the side blocks, 28 mm (3.5 mm)
N_BELOW = 12                           # cells below the square, 44 mm (3.67 mm)
N_ABOVE = 35                           # cells above the square, 124 mm (3.54 mm)
N_DEPTH = 3                            # cells over the 10 mm depth (3.33 mm), as cases/fluidized_bed
N_RADIAL = 12                          # O-grid cells from the tube to the square
FIRST_CELL = 1.2e-4                    # radial size of the cells on the tube [m] (d_p / 10)


def radial_grading(length):
    """blockMesh's expansion (last / first cell) of the N_RADIAL cells that grow
    from FIRST_CELL on the tube over a radial edge of `length`."""
    if FIRST_CELL * N_RADIAL >= length:
        raise ValueError(f"{N_RADIAL} cells of at least {FIRST_CELL} m do not fit in {length} m")
    return blockmesh.geometric_ratio(length, FIRST_CELL, N_RADIAL) ** (N_RADIAL - 1)


def build(refine=1.0):
    xs = [0.0, XC - A, XC, XC + A, W]
    zs = [0.0, ZC - A, ZC, ZC + A, H]
    n_half, n_side, n_below, n_above = (max(1, round(refine * n)) for n in (N_HALF, N_SIDE, N_BELOW, N_ABOVE))
    nx = [n_side, n_half, n_half, n_side]
    nz = [n_below, n_half, n_half, n_above]
    ys = [0.0, DEPTH]
    mesh = blockmesh.BlockMesh()

    def grid(i, k, j):
        return mesh.vertex(("g", i, k, j), (xs[i], ys[j], zs[k]))

    def on_circle(i, k, j):
        return mesh.vertex(("c", i, k, j), blockmesh.on_sphere((xs[i], ys[j], zs[k]), (XC, ys[j], ZC), R))

    for I in range(4):
        for K in range(4):
            if I in (1, 2) and K in (1, 2):
                continue
            hexa = [grid(I, K, 0), grid(I + 1, K, 0), grid(I + 1, K, 1), grid(I, K, 1),
                    grid(I, K + 1, 0), grid(I + 1, K + 1, 0), grid(I + 1, K + 1, 1), grid(I, K + 1, 1)]
            mesh.blocks.append((hexa, (nx[I], N_DEPTH, nz[K]), "simpleGrading (1 1 1)"))

    def ogrid_hexa(P, Q):   # x1 along the half face P -> Q, x2 from the tube out to the square, x3 along y
        return [on_circle(*P, 0), on_circle(*Q, 0), grid(*Q, 0), grid(*P, 0),
                on_circle(*P, 1), on_circle(*Q, 1), grid(*Q, 1), grid(*P, 1)]

    # The square's perimeter, counter-clockwise in (x, z) from its lower left corner,
    # as (i, k) grid indices: corners and mid-face points alternate.
    perimeter = [(1, 1), (2, 1), (3, 1), (3, 2), (3, 3), (2, 3), (1, 3), (1, 2)]
    tube_faces, radial = [], []
    for n in range(8):
        P, Q = perimeter[n], perimeter[(n + 1) % 8]
        cells_t = nx[min(P[0], Q[0])] if P[1] == Q[1] else nz[min(P[1], Q[1])]
        hexa = ogrid_hexa(P, Q)
        if not mesh.right_handed(hexa):   # walk the half face the other way
            P, Q = Q, P
            hexa = ogrid_hexa(P, Q)
        assert mesh.right_handed(hexa), f"O-grid block {P}-{Q} is left-handed"
        p = [mesh.vertices[v] for v in hexa]
        length_p = math.dist(p[0], p[3])
        length_q = math.dist(p[1], p[2])
        g_p, g_q = radial_grading(length_p), radial_grading(length_q)
        radial.append((length_p, g_p))
        radial.append((length_q, g_q))
        # edgeGrading: x1 edges (0-1 3-2 7-6 4-5), x2 edges (0-3 1-2 5-6 4-7), x3 edges.
        grading = f"edgeGrading (1 1 1 1 {g_p:.8g} {g_q:.8g} {g_q:.8g} {g_p:.8g} 1 1 1 1)"
        mesh.blocks.append((hexa, (cells_t, N_RADIAL, N_DEPTH), grading))
        tube_faces.append({hexa[0], hexa[4], hexa[5], hexa[1]})
        for j in (0, 1):
            mesh.arc(on_circle(*P, j), on_circle(*Q, j), (XC, ys[j], ZC), R)

    eps = 1e-12

    def patch_of(face, pts):
        if set(face) in tube_faces:
            return "tube"
        if all(abs(q[2]) < eps for q in pts):
            return "inlet"
        if all(abs(q[2] - H) < eps for q in pts):
            return "outlet"
        if all(abs(q[0]) < eps for q in pts) or all(abs(q[0] - W) < eps for q in pts):
            return "sideWalls"
        if all(abs(q[1]) < eps for q in pts) or all(abs(q[1] - DEPTH) < eps for q in pts):
            return "frontBack"
        return None

    patches = mesh.boundary_patches(["inlet", "outlet", "sideWalls", "frontBack", "tube"], patch_of)
    return mesh, patches, radial


def write(path, refine=1.0):
    mesh, patches, radial = build(refine)
    types = {"inlet": "patch", "outlet": "patch", "sideWalls": "wall", "frontBack": "wall", "tube": "wall"}
    shortest, longest = min(radial), max(radial)
    mesh.write(path, [
        "// Written by cases/immersed_tube_fixed/mesh/make_blockmesh.py. Do not edit: change the script.",
        f"// Bed {W * 1e3:g} x {DEPTH * 1e3:g} x {H * 1e3:g} mm (x, y, z), tube R = {R * 1e3:g} mm along y at "
        f"x = {XC * 1e3:g} mm, z = {ZC * 1e3:g} mm;",
        f"// O-grid to the square of half size {A * 1e3:g} mm, {N_RADIAL} radial cells from {FIRST_CELL * 1e3:g} mm "
        f"(grading {shortest[1]:.3g} on the {shortest[0] * 1e3:.2f} mm",
        f"// mid-face lines, {longest[1]:.3g} on the {longest[0] * 1e3:.2f} mm diagonals); {mesh.cell_count()} cells."],
        patches, types)
    return mesh.cell_count()


def main():
    # absolute(), not resolve(): the free-tube case links this script from its own
    # mesh/ folder and writes its own fluid/.
    here = pathlib.Path(__file__).absolute().parent
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default=str(here.parent / "fluid/system/blockMeshDict"))
    parser.add_argument("--refine", type=float, default=1.0)
    args = parser.parse_args()
    if args.refine <= 0:
        parser.error(f"--refine {args.refine:g}: the factor must be positive")
    cells = write(args.out, args.refine)
    print(f"{args.out}: {cells} cells, tube R = {R} m at ({XC}, {ZC}), first radial cell {FIRST_CELL} m")


if __name__ == "__main__":
    main()
