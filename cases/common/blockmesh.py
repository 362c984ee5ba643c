"""A blockMeshDict being assembled: the part of the cases' mesh generators
(cases/*/mesh/make_blockmesh.py) that does not depend on their geometry.

A generator keeps its dimensions and its block layout and hands this module
the blocks it lays out; the module numbers the vertices (each point once, found
by a key the generator chooses), checks that each hex block is right-handed,
puts arcs through a round body, sorts the faces on the boundary into patches
(and fails if one is left without a patch), grades cells geometrically from a
given first cell, and writes the dictionary. Kept in one place so that every
generator writes the same format and checks the same invariants.

A generator imports it from its own folder, where mesh/blockmesh.py is a
symbolic link to this file: Python puts the folder of the script (its links
resolved) first on sys.path, and the copies of a case folder that the tests
and benchmarks make (links copied as the files they name) bring it along."""
import math
import pathlib

# The six faces of a hex block as its vertex numbers, in blockMesh's order
# (x1 min, x1 max, x2 min, x2 max, x3 min, x3 max), each seen from outside.
HEX_FACES = ((0, 4, 7, 3), (1, 2, 6, 5), (0, 1, 5, 4), (3, 7, 6, 2), (0, 3, 2, 1), (4, 5, 6, 7))


def geometric_ratio(length, first, n):
    """Ratio r of n cells growing geometrically from `first` that fill `length`
    (r < 1 where n cells of size `first` would overfill it; 1 for a single cell,
    which is the whole length)."""
    if n == 1:
        return 1.0
    if length <= first:
        raise ValueError(f"{n} cells starting with {first} m do not fit in {length} m")

    def total(r):
        return first * n if abs(r - 1) < 1e-12 else first * (r ** n - 1) / (r - 1)

    lo, hi = 0.0, 2.0
    while total(hi) < length:
        lo, hi = hi, 2 * hi
    for _ in range(200):
        r = 0.5 * (lo + hi)
        lo, hi = (r, hi) if total(r) < length else (lo, r)
    return 0.5 * (lo + hi)


def on_sphere(point, centre, radius):
    """`point` moved along the line from `centre` onto the sphere of `radius`
    (onto the circle, for a centre in the point's plane normal to a cylinder's axis)."""
    d = [point[i] - centre[i] for i in range(3)]
    s = radius / math.hypot(*d)
    return tuple(centre[i] + d[i] * s for i in range(3))


class BlockMesh:
    """Vertices, hex blocks, arcs, projected faces and patches of one blockMeshDict."""

    def __init__(self):
        self.vertices = []   # (x, y, z) [m], a vertex's number is its index
        self._numbers = {}   # generator's key -> vertex number
        self.blocks = []     # (8 vertex numbers, (n1, n2, n3) cells, grading text such as "simpleGrading (1 1 1)")
        self.arcs = {}       # (vertex number, vertex number), ascending -> a point on the arc between them
        self.projected = []  # (4 vertex numbers of a block face, geometry name the face is projected onto)

    def vertex(self, key, point):
        """The number of the vertex `key`, added at `point` the first time."""
        if key not in self._numbers:
            self._numbers[key] = len(self.vertices)
            self.vertices.append(point)
        return self._numbers[key]

    def right_handed(self, hexa):
        """Whether the block's x1, x2 and x3 edges at its vertex 0 form a right-handed set,
        which blockMesh requires (a left-handed block has a negative volume)."""
        p = [self.vertices[v] for v in hexa]
        a, b, c = ([p[k][d] - p[0][d] for d in range(3)] for k in (1, 3, 4))
        return (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                + a[2] * (b[0] * c[1] - b[1] * c[0])) > 0

    def arc(self, a, b, centre, radius):
        """The edge between vertices a and b as an arc of the sphere (or circle) of
        `radius` around `centre`, through the midpoint of its chord moved onto it."""
        key = tuple(sorted((a, b)))
        if key not in self.arcs:
            pa, pb = self.vertices[a], self.vertices[b]
            self.arcs[key] = on_sphere([0.5 * (pa[d] + pb[d]) for d in range(3)], centre, radius)

    def cell_count(self):
        return sum(n[0] * n[1] * n[2] for _, n, _ in self.blocks)

    def boundary_patches(self, names, patch_of):
        """The block faces that no other block shares, by patch: {name: [faces]} in the
        order of `names`, without the empty ones. `patch_of(face, points)` names the
        patch of a boundary face (its vertex numbers and their points)."""
        shared = {}
        for hexa, _, _ in self.blocks:
            for f in HEX_FACES:
                key = frozenset(hexa[i] for i in f)
                shared[key] = shared.get(key, 0) + 1
        patches = {name: [] for name in names}
        for hexa, _, _ in self.blocks:
            for f in HEX_FACES:
                face = [hexa[i] for i in f]
                if shared[frozenset(face)] > 1:
                    continue
                name = patch_of(face, [self.vertices[v] for v in face])
                assert name in patches, f"boundary face {face} at {[self.vertices[v] for v in face]} got patch {name}"
                patches[name].append(face)
        return {name: faces for name, faces in patches.items() if faces}

    def write(self, path, comments, patches, types, geometry=None):
        """Writes the dictionary to `path` (making its folder): `comments` (lines with
        their //) after the header, the boundary `patches` ({name: [faces]}) with
        their `types` ({name: OpenFOAM patch type}), and the `geometry` ({name:
        definition}) that projected faces refer to."""
        out = ["FoamFile { version 2.0; format ascii; class dictionary; object blockMeshDict; }"]
        out += comments
        out += ["scale 1;"]
        if geometry:
            out += ["geometry", "{"] + [f"    {name} {{ {text} }}" for name, text in geometry.items()] + ["}"]
        out += ["vertices", "("]
        out += [f"    ({p[0]:.10g} {p[1]:.10g} {p[2]:.10g})  // {i}" for i, p in enumerate(self.vertices)]
        out += [");", "blocks", "("]
        out += [f"    hex ({' '.join(map(str, hexa))}) ({n[0]} {n[1]} {n[2]}) {g}" for hexa, n, g in self.blocks]
        out += [");", "edges", "("]
        out += [f"    arc {a} {b} ({p[0]:.10g} {p[1]:.10g} {p[2]:.10g})" for (a, b), p in self.arcs.items()]
        if self.projected:
            out += [");", "faces", "("]
            out += [f"    project ({' '.join(map(str, f))}) {g}" for f, g in self.projected]
        out += [");", "boundary", "("]
        for name, faces in patches.items():
            out += [f"    {name}", "    {", f"        type {types[name]};", "        faces", "        ("]
            out += [f"            ({' '.join(map(str, f))})" for f in faces]
            out += ["        );", "    }"]
        out += [");", "mergePatchPairs ();", ""]
        path = pathlib.Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text("\n".join(out))
