#!/usr/bin/python3
"""Writes the blockMeshDict of the ten Cate quarter domain: a sphere of radius R
on the z axis, cut by the symmetry planes x = 0 and y = 0, in the box
[0, L] x [0, L] x [0, H].

Layout: blocks in a 2 x 2 x 3 arrangement, x and y split at a, z at zc - a and
zc + a. The central block [0, a]^2 x [zc - a, zc + a] holds the quarter sphere:
it is replaced by an O-grid of four blocks between the sphere (projected onto
the `sphere` geometry of blockMesh) and the cube faces +x, +y, -z and +z.
One parameter sets the refinement: m, the cells along a quarter-cube edge of
length a (the cube faces carry m x m or m x 2m cells); every other count
follows from it, so the levels are the same mesh at another resolution.
The vertex numbering, the patch sorting and the writer are
cases/common/blockmesh.py's (mesh/blockmesh.py links to it).

Usage: make_blockmesh.py --level coarse|medium|fine [--height H] [--half-width W]
                        [--open-ends] [--out FILE]
--height, --half-width and --open-ends (floor and top as patches `inlet` and
`outlet`) serve the fixed-sphere pre-check (mesh/precheck), not the coupled case."""
import argparse
import math
import pathlib
import sys

try:
    import blockmesh   # mesh/blockmesh.py, a link to cases/common/blockmesh.py: Python looks in this script's folder
except ModuleNotFoundError as e:
    sys.exit(f"{__file__}: {e}: put cases/common/blockmesh.py (or a link to it) in {sys.path[0]}")

# Cells along a quarter-cube edge per level. Around a great circle there are
# 8 m cells, i.e. 8 m / pi cells per diameter at the surface: 7.6, 12.7, 17.8.
LEVELS = {"coarse": 3, "medium": 5, "fine": 7}

R = 0.0075                 # sphere radius [m] (ten Cate: D = 15 mm)
CENTRE_Z = 0.1275          # sphere centre: bottom 120 mm above the floor [m]
L = 0.05                   # half width of the 100 x 100 mm box [m]
H = 0.16                   # box height [m]
A = 1.5 * R                # half size of the cube around the sphere [m]
RADIAL_EXPANSION = 4.0     # O-grid: outermost / innermost radial cell
GROWTH = 1.08              # outer blocks: largest ratio of neighbouring cells
MAX_CELL = 2.0             # outer blocks: largest cell / cube-face cell
ABOVE_CELL = 0.3           # cells above the sphere / cube-face cell: that region
                           # is stretched in z by the mesh motion as the body falls
                           # (3.8 times after the 60 mm fall to the terminal velocity)


def graded(length, first, growth, largest):
    """Cells and blockMesh grading of a segment whose first cell (at its start)
    is `first`, growing by at most `growth` per cell up to `largest`, then
    uniform. Returns (n, sections) with sections [(length fraction, cell
    fraction, last/first)] in the segment's direction."""
    n_grow = max(1, math.ceil(math.log(largest / first) / math.log(growth)))
    grow_len = first * (growth ** n_grow - 1) / (growth - 1)
    if grow_len >= length:
        n = max(1, math.ceil(math.log(1 + length * (growth - 1) / first) / math.log(growth)))
        r = blockmesh.geometric_ratio(length, first, n)
        return n, [(1.0, 1.0, r ** (n - 1))]
    n_flat = max(1, round((length - grow_len) / largest))
    n = n_grow + n_flat
    return n, [(grow_len / length, n_grow / n, growth ** (n_grow - 1)),
               ((length - grow_len) / length, n_flat / n, 1.0)]


def reverse(sections):
    """The same grading seen from the segment's other end."""
    return [(lf, cf, 1.0 / e) for lf, cf, e in reversed(sections)]


def grading_text(sections):
    if len(sections) == 1:
        return f"{sections[0][2]:.6g}"
    return "(" + " ".join(f"({lf:.6g} {cf:.6g} {e:.6g})" for lf, cf, e in sections) + ")"


def build(m, height, half_width, open_ends):
    h_cube = A / m
    z1, z2 = CENTRE_Z - A, CENTRE_Z + A
    xs, ys, zs = [0.0, A, half_width], [0.0, A, half_width], [0.0, z1, z2, height]

    n_side, side = graded(half_width - A, h_cube, GROWTH, MAX_CELL * h_cube)
    n_below, below = graded(z1, h_cube, GROWTH, MAX_CELL * h_cube)
    n_above = max(1, math.ceil((height - z2) / (ABOVE_CELL * h_cube)))
    n_radial = 2 * m
    counts_x = [(m, [(1.0, 1.0, 1.0)]), (n_side, side)]
    counts_z = [(n_below, reverse(below)), (2 * m, [(1.0, 1.0, 1.0)]), (n_above, [(1.0, 1.0, 1.0)])]

    mesh = blockmesh.BlockMesh()
    centre = (0.0, 0.0, CENTRE_Z)

    def grid(i, j, k):
        return mesh.vertex(("g", i, j, k), (xs[i], ys[j], zs[k]))

    def on_sphere(i, j, k):
        return mesh.vertex(("s", i, j, k), blockmesh.on_sphere((xs[i], ys[j], zs[k]), centre, R))

    def simple_grading(g):
        return f"simpleGrading ({grading_text(g[0])} {grading_text(g[1])} {grading_text(g[2])})"

    for I in range(2):
        for J in range(2):
            for K in range(3):
                if (I, J, K) == (0, 0, 1):
                    continue
                hexa = [grid(I, J, K), grid(I + 1, J, K), grid(I + 1, J + 1, K), grid(I, J + 1, K),
                        grid(I, J, K + 1), grid(I + 1, J, K + 1), grid(I + 1, J + 1, K + 1), grid(I, J + 1, K + 1)]
                mesh.blocks.append((hexa, (counts_x[I][0], counts_x[J][0], counts_z[K][0]),
                                    simple_grading((counts_x[I][1], counts_x[J][1], counts_z[K][1]))))

    # O-grid: each cube face that is not a symmetry plane, with the sphere patch under it.
    cube_faces = [[(1, 0, 1), (1, 1, 1), (1, 1, 2), (1, 0, 2)],   # +x
                  [(0, 1, 1), (0, 1, 2), (1, 1, 2), (1, 1, 1)],   # +y
                  [(0, 0, 1), (0, 1, 1), (1, 1, 1), (1, 0, 1)],   # -z
                  [(0, 0, 2), (1, 0, 2), (1, 1, 2), (0, 1, 2)]]   # +z
    body_faces = []
    uniform = [(1.0, 1.0, 1.0)]
    for quad in cube_faces:
        inner = [on_sphere(*q) for q in quad]
        hexa = inner + [grid(*q) for q in quad]
        assert mesh.right_handed(hexa), f"O-grid block {quad} is left-handed"

        def cells(a, b):   # along a cube edge: m cells in x or y, 2m in z
            return 2 * m if a[2] != b[2] else m

        mesh.blocks.append((hexa, (cells(quad[0], quad[1]), cells(quad[0], quad[3]), n_radial),
                            simple_grading((uniform, uniform, [(1.0, 1.0, RADIAL_EXPANSION)]))))
        mesh.projected.append((inner, "sphere"))
        body_faces.append(set(inner))
        for a_, b_ in zip(inner, inner[1:] + inner[:1]):
            mesh.arc(a_, b_, centre, R)

    # Boundary faces by where they lie; the sphere's faces are the body.
    def patch_of(face, pts):
        if set(face) in body_faces:
            return "body"
        if all(abs(q[0]) < 1e-12 for q in pts):
            return "symmetryX"
        if all(abs(q[1]) < 1e-12 for q in pts):
            return "symmetryY"
        if open_ends and all(abs(q[2]) < 1e-12 for q in pts):
            return "inlet"
        if open_ends and all(abs(q[2] - height) < 1e-12 for q in pts):
            return "outlet"
        if (all(abs(q[0] - half_width) < 1e-12 for q in pts) or all(abs(q[1] - half_width) < 1e-12 for q in pts)
                or all(abs(q[2]) < 1e-12 for q in pts) or all(abs(q[2] - height) < 1e-12 for q in pts)):
            return "walls"
        return None

    return mesh, mesh.boundary_patches(["body", "walls", "symmetryX", "symmetryY", "inlet", "outlet"], patch_of)


def write(path, level, m, height, half_width, open_ends):
    mesh, patches = build(m, height, half_width, open_ends)
    types = {"body": "wall", "walls": "wall", "symmetryX": "symmetryPlane", "symmetryY": "symmetryPlane",
             "inlet": "patch", "outlet": "patch"}
    mesh.write(path, [
        f"// Written by cases/sphere_sedimentation/mesh/make_blockmesh.py --level {level}:",
        f"// quarter of the ten Cate box, sphere R = {R} m at (0 0 {CENTRE_Z}), m = {m} cells per",
        f"// quarter-cube edge ({8 * m / math.pi:.1f} cells per diameter at the surface). Do not edit."],
        patches, types, geometry={"sphere": f"type sphere; origin (0 0 {CENTRE_Z}); radius {R};"})


def main():
    here = pathlib.Path(__file__).resolve().parent
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--level", choices=sorted(LEVELS), default="coarse")
    parser.add_argument("--height", type=float, default=H,
                        help="box height [m] (default the experiment's 0.16; taller for the fixed-sphere pre-check)")
    parser.add_argument("--half-width", type=float, default=L,
                        help="box half width [m] (default the experiment's 0.05)")
    parser.add_argument("--open-ends", action="store_true",
                        help="floor and top as patches inlet and outlet instead of walls")
    parser.add_argument("--out", default=str(here.parent / "fluid/system/blockMeshDict"))
    args = parser.parse_args()
    if args.height <= CENTRE_Z + A:
        parser.error(f"--height {args.height} must be above the O-grid's top, {CENTRE_Z + A} m")
    if args.half_width <= 2 * A:
        parser.error(f"--half-width {args.half_width} must exceed twice the cube's half size, {2 * A} m")
    write(args.out, args.level, LEVELS[args.level], args.height, args.half_width, args.open_ends)
    print(f"{args.out}: level {args.level}, m = {LEVELS[args.level]}, "
          f"{8 * LEVELS[args.level] / math.pi:.1f} cells per diameter at the surface")


if __name__ == "__main__":
    main()
