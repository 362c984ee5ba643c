"""Reading and drawing the output of the immersed-tube beds (cases/immersed_tube_fixed,
cases/immersed_tube_free; each case's `check` uses it): the case file's parameters,
pfcFluidFoam's mesh, void fraction fields and monitors, LIGGGHTS' per-window record
(dem/bed<tag>.txt) and particle snapshots (dem/post<tag>/particles_<step>.txt).

The fluid mesh is the body-fitted one of mesh/make_blockmesh.py extruded over the
depth: every (x, z) column of cells holds N_DEPTH cells, so fields are shown and
measured as depth averages on the x-z polygons of the front (y = 0) faces.
The free tube's mesh moves: its points are read from the time folder when it holds
polyMesh/points (OpenFOAM writes them there for a moving mesh)."""
import math
import os
import pathlib
import re
import sys

try:
    import numpy as np
    import matplotlib
except ImportError:  # a Python without them (e.g. pyenv's): Debian's has both
    if os.path.realpath(sys.executable) != os.path.realpath("/usr/bin/python3") and os.path.exists("/usr/bin/python3"):
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    raise
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

G = 9.81


class CheckError(Exception):
    """Output missing, short or malformed: the check cannot measure (exit status 2)."""


def read(path):
    path = pathlib.Path(path)
    if not path.exists():
        raise CheckError(f"{path} does not exist")
    return path.read_text()


def number(pattern, text, what):
    m = re.search(pattern, text)
    if not m:
        raise CheckError(f"cannot find {what} (pattern {pattern!r})")
    return float(m.group(1))


# ---------------------------------------------------------------- the case file
def case_parameters(case_file, here):
    """Folders, times and physics of a case file of this folder and its inputs."""
    text = read(case_file)
    p = {"case": pathlib.Path(case_file)}
    m = re.search(r"-case,\s*([\w.\-]+)", text)
    p["fluid"] = here / (m.group(1) if m else "fluid")
    m = re.search(r"PFC_DEM_TAG=([\w.\-]*)", text)
    p["tag"] = m.group(1) if m else ""
    p["window"] = number(r"window:\s*([-+.eE0-9]+)", text, f"time.window in {case_file}")
    p["end"] = number(r"\bend:\s*([-+.eE0-9]+)", text, f"time.end in {case_file}")
    dem = re.search(r"role:\s*dem.*?\bdt:\s*([-+.eE0-9]+)", text, re.S)
    if not dem:
        raise CheckError(f"{case_file}: no dem participant with a dt")
    p["dem_dt"] = float(dem.group(1))
    p["windows"] = round(p["end"] / p["window"])
    tp = read(p["fluid"] / "constant/transportProperties")
    p["nu"] = number(r"\bnu\s+([-+.eE0-9]+);", tp, "nu in transportProperties")
    p["rho_f"] = number(r"\brho\s+([-+.eE0-9]+);", tp, "rho in transportProperties")
    u = read(p["fluid"] / "0/U")
    p["U"] = number(r"inlet\s*\{[^}]*uniform\s*\(\s*0\s+0\s+([-+.eE0-9]+)\s*\)", u, "the inlet velocity in 0/U")
    script = read(here / "dem/in.liggghts")
    p["r_p"] = number(r"radius constant\s+([-+.eE0-9]+)", script, "the particle radius in dem/in.liggghts")
    p["rho_p"] = number(r"density constant\s+([-+.eE0-9]+)", script, "the particle density in dem/in.liggghts")
    p["N"] = int(number(r"particles_in_region\s+(\d+)", script, "the particle number in dem/in.liggghts"))
    p["v_p"] = 4.0 / 3.0 * math.pi * p["r_p"] ** 3
    p["m_p"] = p["rho_p"] * p["v_p"]
    cp = read(p["fluid"] / "constant/couplingProperties")
    c = re.search(r"centre\s*\(\s*([-+.eE0-9]+)\s+([-+.eE0-9]+)\s+([-+.eE0-9]+)\s*\)", cp)
    if not c:
        raise CheckError(f"{p['fluid']}/constant/couplingProperties: no body centre")
    p["tube_centre"] = np.array([float(v) for v in c.groups()])
    return p


# ---------------------------------------------------------------- the fluid mesh
def _list_block(text, path):
    """The body of the first OpenFOAM list `N ( ... )` after the header."""
    body = text[text.index("}") + 1:] if "FoamFile" in text else text
    m = re.search(r"(\d+)\s*\(", body)
    if not m:
        raise CheckError(f"{path}: no list")
    return int(m.group(1)), body[m.end():]


def read_points(path):
    text = read(path)
    n, rest = _list_block(text, path)
    values = re.findall(r"\(([-+.eE0-9]+)\s+([-+.eE0-9]+)\s+([-+.eE0-9]+)\)", rest[:rest.rindex(")")])
    pts = np.array(values, dtype=float)
    if len(pts) != n:
        raise CheckError(f"{path}: {len(pts)} points, the list says {n}")
    return pts


def read_labels(path):
    text = read(path)
    n, rest = _list_block(text, path)
    labels = np.array(rest[:rest.index(")")].split(), dtype=int)
    if len(labels) != n:
        raise CheckError(f"{path}: {len(labels)} labels, the list says {n}")
    return labels


def read_faces(path):
    text = read(path)
    n, rest = _list_block(text, path)
    faces = [[int(v) for v in f.split()] for f in re.findall(r"\d+\(([\d\s]+)\)", rest)]
    if len(faces) != n:
        raise CheckError(f"{path}: {len(faces)} faces, the list says {n}")
    return faces


def read_boundary(path):
    text = read(path)
    body = text[text.index("}") + 1:]
    return {name: (int(nf), int(sf)) for name, nf, sf in
            re.findall(r"(\w+)\s*\{[^}]*?nFaces\s+(\d+);\s*startFace\s+(\d+);", body, re.S)}


class Mesh:
    """The x-z columns of the fluid mesh: for every cell its column, for every
    column its polygon (the front face) and its cells."""

    def __init__(self, fluid, points=None):
        poly = pathlib.Path(fluid) / "constant/polyMesh"
        self.points0 = read_points(poly / "points")
        faces = read_faces(poly / "faces")
        owner = read_labels(poly / "owner")
        neighbour = read_labels(poly / "neighbour")
        boundary = read_boundary(poly / "boundary")
        self.n_cells = int(max(owner.max(), neighbour.max())) + 1
        self.poly = poly
        self.faces, self.owner, self.neighbour = faces, owner, neighbour
        cell_faces = [[] for _ in range(self.n_cells)]
        for f, c in enumerate(owner):
            cell_faces[c].append(f)
        for f, c in enumerate(neighbour):
            cell_faces[c].append(f)
        self.cell_points = [sorted({v for f in fl for v in faces[f]}) for fl in cell_faces]
        if "frontBack" not in boundary:
            raise CheckError(f"{poly}/boundary: no patch frontBack")
        n, start = boundary["frontBack"]
        self.front = [f for f in range(start, start + n)]
        self.boundary = boundary
        self.set_points(self.points0 if points is None else points)

    def set_points(self, points):
        self.points = points
        self.centres = np.array([points[cp].mean(axis=0) for cp in self.cell_points])
        front = [f for f in self.front if abs(points[self.faces[f]][:, 1].max()) < 1e-9]
        key = {}
        col = np.full(self.n_cells, -1)
        polys, owners = [], []
        for f in front:
            c = self.owner[f]
            col[c] = len(polys)
            polys.append(points[self.faces[f]][:, [0, 2]])
            owners.append(c)
        # Cells behind a front cell share its (x, z) centre.
        for j, c in enumerate(owners):
            key[(round(self.centres[c, 0] * 1e7), round(self.centres[c, 2] * 1e7))] = j
        for c in range(self.n_cells):
            if col[c] < 0:
                k = (round(self.centres[c, 0] * 1e7), round(self.centres[c, 2] * 1e7))
                if k not in key:
                    raise CheckError("a cell lies behind no front face: the mesh is not an extrusion over y")
                col[c] = key[k]
        self.column = col
        self.polygons = polys
        self.n_columns = len(polys)
        self.columns_xz = np.array([self.centres[c][[0, 2]] for c in owners])
        self.volumes = cell_volumes(self)

    def floor_area(self):
        """The bed's cross-section, width times depth, of the reference mesh's bounds
        (the walls do not move): the area its pressure drop acts on."""
        lo, hi = self.points0.min(axis=0), self.points0.max(axis=0)
        return (hi[0] - lo[0]) * (hi[1] - lo[1])

    def depth_mean(self, cell_values):
        """Volume-weighted mean over the cells of each column."""
        num = np.bincount(self.column, weights=cell_values * self.volumes, minlength=self.n_columns)
        den = np.bincount(self.column, weights=self.volumes, minlength=self.n_columns)
        return num / den

    def column_areas(self):
        return np.array([polygon_area(p) for p in self.polygons])

    def column_pairs(self):
        """Pairs (a, b), a < b, of neighbouring columns, from the faces between their cells."""
        a = self.column[self.owner[:len(self.neighbour)]]
        b = self.column[self.neighbour]
        keep = a != b
        return {(min(i, j), max(i, j)) for i, j in zip(a[keep], b[keep])}


def polygon_area(p):
    x, z = p[:, 0], p[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(z, 1)) - np.dot(z, np.roll(x, 1)))


def cell_volumes(mesh):
    """Volume of each cell: its column's front polygon times its extent in y
    (the mesh is an extrusion over y)."""
    areas = np.array([polygon_area(p) for p in mesh.polygons])
    span = np.array([np.ptp(mesh.points[cp][:, 1]) for cp in mesh.cell_points])
    return areas[mesh.column] * span


def time_folders(fluid, field="voidfraction"):
    """[(t, folder)] of the fluid's time folders holding `field`, in time order (t > 0)."""
    out = []
    for entry in pathlib.Path(fluid).iterdir():
        try:
            t = float(entry.name)
        except ValueError:
            continue
        if t > 0 and (entry / field).exists():
            out.append((t, entry))
    return sorted(out)


def read_scalar_field(path, n):
    text = read(path)
    m = re.search(r"internalField\s+nonuniform\s+List<scalar>\s*(\d+)\s*\(", text)
    if m:
        values = np.array(text[m.end():text.index(")", m.end())].split(), dtype=float)
        if len(values) != int(m.group(1)) or len(values) != n:
            raise CheckError(f"{path}: {len(values)} values, expected {n}")
        return values
    m = re.search(r"internalField\s+uniform\s+([-+.eE0-9]+)", text)
    if m:
        return np.full(n, float(m.group(1)))
    raise CheckError(f"cannot read the internalField of {path}")


def read_monitors(fluid, windows, columns):
    path = pathlib.Path(fluid) / "postProcessing/pfc/monitors.csv"
    if not path.exists():
        raise CheckError(f"{path} does not exist: run the case first")
    d = np.atleast_1d(np.genfromtxt(path, delimiter=",", names=True))
    missing = [c for c in columns if d.dtype.names is None or c not in d.dtype.names]
    if missing:
        raise CheckError(f"{path}: no column {', '.join(missing)}")
    if len(d) != windows:
        raise CheckError(f"{path}: {len(d)} rows, the case file asks for {windows} windows: the run did not finish")
    if any(np.isnan(d[c]).any() for c in columns):
        raise CheckError(f"{path}: a value that is not a number")
    return d


# ---------------------------------------------------------------- the DEM output
def print_file(path, columns, at_least):
    """{name: array} of a LIGGGHTS `fix print` file whose title line names the columns."""
    path = pathlib.Path(path)
    if not path.exists():
        raise CheckError(f"{path} does not exist: the DEM script writes it every window (fix bed ... print)")
    names, rows = None, []
    for n, line in enumerate(path.read_text().splitlines(), 1):
        if not line.strip():
            continue
        if line.startswith("#"):
            names = names or re.findall(r"([^\s\[#]+)(?:\[[^\]]*\])?", line)
            continue
        if names is None:
            raise CheckError(f"{path}:{n}: numbers before the title line")
        try:
            row = [float(v) for v in line.split()]
        except ValueError:
            raise CheckError(f"{path}:{n}: not a row of numbers: {line!r}")
        if len(row) != len(names):
            raise CheckError(f"{path}:{n}: {len(row)} values, the title names {len(names)}")
        rows.append(row)
    missing = [c for c in columns if names is None or c not in names]
    if missing:
        raise CheckError(f"{path}: no column {', '.join(missing)}")
    if len(rows) < at_least:
        raise CheckError(f"{path}: {len(rows)} rows, at least {at_least} needed (one per window)")
    table = np.array(rows)
    return {name: table[:, names.index(name)] for name in columns}


def particle_snapshots(dem_folder, tag, dem_dt):
    """[(coupled time, path)] of the dumps in dem/post<tag>/: the first one is written
    at the coupling's start, the others every dump interval in DEM steps of dem_dt."""
    folder = pathlib.Path(dem_folder) / f"post{tag}"
    if not folder.exists():
        raise CheckError(f"{folder} does not exist: the DEM script dumps the particles there")
    steps = sorted(int(m.group(1)) for f in folder.iterdir() if (m := re.match(r"particles_(\d+)\.txt$", f.name)))
    if not steps:
        raise CheckError(f"{folder}: no particles_<step>.txt")
    return [((s - steps[0]) * dem_dt, folder / f"particles_{s}.txt") for s in steps]


def read_particles(path):
    """id, x, y, z, vx, vy, vz of a LIGGGHTS dump custom file (columns by its header)."""
    lines = read(path).splitlines()
    try:
        i = next(k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    except StopIteration:
        raise CheckError(f"{path}: no ITEM: ATOMS line")
    names = lines[i].split()[2:]
    data = np.loadtxt(lines[i + 1:], ndmin=2)
    if data.shape[1] != len(names):
        raise CheckError(f"{path}: {data.shape[1]} columns, the header names {len(names)}")
    return {n: data[:, k] for k, n in enumerate(names)}


# ---------------------------------------------------------------- drawing
def draw_snapshots(out, frames, mesh_for, tube_at, width, height, title):
    """Rows of (particles coloured by speed | depth-averaged void fraction) at the
    frames [(t, particles, voidfraction cells, body centre (x, z))]."""
    n = len(frames)
    fig, axes = plt.subplots(1, 2 * n, figsize=(2.1 * 2 * n, 5.6), sharey=True)
    axes = np.atleast_1d(axes)
    sc = pc = None
    for k, (t, parts, eps, centre) in enumerate(frames):
        ax_p, ax_v = axes[2 * k], axes[2 * k + 1]
        speed = np.sqrt(parts["vx"] ** 2 + parts["vy"] ** 2 + parts["vz"] ** 2)
        order = np.argsort(parts["y"])
        sc = ax_p.scatter(1e3 * parts["x"][order], 1e3 * parts["z"][order], c=speed[order], s=0.6, cmap="jet",
                          vmin=0, vmax=1.0, linewidths=0)
        mesh = mesh_for(t)
        pc = PolyCollection([1e3 * p for p in mesh.polygons], array=mesh.depth_mean(eps), cmap="viridis", linewidths=0.2,
                            edgecolors="face")
        pc.set_clim(0.35, 1.0)
        ax_v.add_collection(pc)
        for ax in (ax_p, ax_v):
            ax.add_patch(plt.Circle((1e3 * centre[0], 1e3 * centre[1]), 1e3 * tube_at, color="0.4", zorder=3))
            ax.set_xlim(0, 1e3 * width)
            ax.set_ylim(0, 1e3 * height)
            ax.set_aspect("equal")
            ax.set_xticks([0, 44, 88])
        ax_p.set_title(f"t = {t:.2f} s\nparticles", fontsize=8)
        ax_v.set_title(f"t = {t:.2f} s\nvoid fraction", fontsize=8)
    axes[0].set_ylabel("z [mm]")
    fig.suptitle(title, fontsize=10)
    fig.subplots_adjust(left=0.05, right=0.9, top=0.86, bottom=0.08, wspace=0.08)
    cax1 = fig.add_axes([0.915, 0.5, 0.012, 0.35])
    cax2 = fig.add_axes([0.915, 0.08, 0.012, 0.35])
    fig.colorbar(sc, cax=cax1, label="particle speed [m/s]")
    fig.colorbar(pc, cax=cax2, label="void fraction")
    fig.savefig(out, dpi=130)
    plt.close(fig)
