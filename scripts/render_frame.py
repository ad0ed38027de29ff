#!/usr/bin/python3
"""Draw one output frame (a .vtu, or a frame of a .pvd series) as a coloured 2D picture.

Usage:
    /usr/bin/python3 scripts/render_frame.py FRAME.vtu|SERIES.pvd FIELD OUT.png
        [--frame K] [--cell] [--scale S] [--title T] [--units-scale U --units LABEL]
        [--cmap NAME] [--clim a b] [--xlim a b] [--ylim a b] [--edges auto|on|off]
        [--over FRAME.vtu|SERIES.pvd ...]

Every series of docs/output.md draws: triangles (blocks, PCMM elements) are filled, vertices
(particles) are discs of their `radius` point array (dots without one), lines (the contact network,
the point-edge springs) are segments, each coloured by FIELD.

Reads the file with VTK's own XML reader (vtkXMLUnstructuredGridReader), so a picture also
shows that VTK, hence ParaView, reads the output; draws with matplotlib's Agg backend
(tripcolor), no GL or display needed. Needs Debian's /usr/bin/python3 (python3-vtk9,
matplotlib, numpy).

FRAME.vtu | SERIES.pvd  a VTK unstructured grid, or a ParaView collection
                        (<DataSet timestep="t" part="0" file="blocks_00016.vtu"/>). For a .pvd,
                        --frame K picks the K-th time step (0-based; negative counts from the
                        end; default: the last); all parts of that time step are drawn. For a
                        .vtu, the time is looked up in a .pvd beside it that lists the file.
FIELD                   a point array (default) or, with --cell, a cell array. A vector array
                        is drawn as its magnitude, or one component with FIELD:x, FIELD:y,
                        FIELD:z (or FIELD:0..N-1; FIELD:mag for the magnitude).
--scale S               draw the mesh at reference + S x displacement (point array
                        `displacement`) instead of at the current positions (the points), to
                        magnify small deformations; the reference outline is drawn dashed.
--units-scale U         multiply the values by U (e.g. 1e-6 with --units MPa for stresses in Pa).
--units LABEL           units shown on the colour bar.
--cmap NAME             matplotlib colour map. Default: viridis, or RdBu_r with limits symmetric
                        about zero when the values change sign; an integer-valued field with few
                        values (e.g. `yield`) gets a discrete colour bar.
--clim a b              colour limits (in the scaled units).
--xlim a b, --ylim a b  zoom to this window (metres); the figure's shape follows the window.
--edges auto|on|off     draw the element edges (thin); auto: only when at most 20000 triangles
                        are in view.
--over FILE             draw another series' cells on top, uncoloured (thin dark lines: its
                        segments and its triangles' edges), at the same frame index (a .pvd) or
                        as given (a .vtu); e.g. the springs over the particles. Repeatable.

Exit status: 0 when the PNG was written; 1 when the file, the frame or the field is missing or
unreadable (the available arrays are listed); 2 on bad usage.
"""

import argparse
import math
import os
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.collections  # noqa: E402
import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.tri as mtri  # noqa: E402
import numpy as np  # noqa: E402

try:
    import vtk  # noqa: E402
    from vtk.util import numpy_support as vnp  # noqa: E402
except ImportError:  # pragma: no cover - depends on the interpreter
    sys.exit("render_frame.py: error: no `vtk` module; run with Debian's /usr/bin/python3 "
             "(package python3-vtk9)")

PROG = "render_frame.py"
COMPONENTS = {"x": 0, "y": 1, "z": 2, "mag": None, "magnitude": None}
EDGE_AUTO_MAX = 20000

# Cell arrays holding category codes: code -> name (the colour bar is labelled with the names).
# `yield` is the YieldRegion code of libfem/include/cdem/fem/material.hpp.
CATEGORIES = {
    "yield": {0: "elastic", 1: "shear", 2: "tension", 3: "shear edge", 4: "corner", 5: "apex"},
}
CATEGORY_COLOURS = ["#d9d9d9", "#d62728", "#1f77b4", "#ff7f0e", "#9467bd", "#2ca02c",
                    "#8c564b", "#e377c2"]

# VTK cell type -> the corner nodes, in order around the cell, used to draw it.
VTK_VERTEX, VTK_POLY_VERTEX, VTK_LINE, VTK_POLY_LINE = 1, 2, 3, 4
VTK_TRIANGLE, VTK_POLYGON, VTK_PIXEL, VTK_QUAD = 5, 7, 8, 9
VTK_QUADRATIC_TRIANGLE, VTK_QUADRATIC_QUAD = 22, 23
VTK_BIQUADRATIC_QUAD, VTK_BIQUADRATIC_TRIANGLE = 28, 34


class Failure(Exception):
    """An error to report on stderr, exiting with status 1."""


def warn(msg):
    print(f"{PROG}: warning: {msg}", file=sys.stderr)


# --------------------------------------------------------------------------------------------
# Reading
# --------------------------------------------------------------------------------------------


def read_pvd(path):
    """[(time, [file, ...]), ...] from a ParaView collection, files resolved to paths."""
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        raise Failure(f"cannot read {path}: {e}")
    base = os.path.dirname(os.path.abspath(path))
    frames = []
    for ds in root.iter("DataSet"):
        name = ds.get("file")
        if not name:
            continue
        try:
            t = float(ds.get("timestep", "nan"))
        except ValueError:
            t = float("nan")
        f = name if os.path.isabs(name) else os.path.join(base, name)
        # Several parts of one time step are listed one after another with the same timestep.
        if frames and (frames[-1][0] == t or (math.isnan(t) and math.isnan(frames[-1][0]))):
            frames[-1][1].append(f)
        else:
            frames.append((t, [f]))
    if not frames:
        raise Failure(f"{path} lists no <DataSet file=...> entries")
    return frames


def time_from_sibling_pvd(vtu):
    """The time of `vtu` from a .pvd in its folder that lists it, or None."""
    folder = os.path.dirname(os.path.abspath(vtu))
    target = os.path.abspath(vtu)
    try:
        names = sorted(n for n in os.listdir(folder) if n.endswith(".pvd"))
    except OSError:
        return None
    for n in names:
        try:
            frames = read_pvd(os.path.join(folder, n))
        except Failure:
            continue
        for t, files in frames:
            if any(os.path.abspath(f) == target for f in files):
                return t
    return None


def read_vtu(path):
    if not os.path.isfile(path):
        raise Failure(f"no such file: {path}")
    reader = vtk.vtkXMLUnstructuredGridReader()
    if not reader.CanReadFile(path):
        raise Failure(f"VTK cannot read {path} as an XML unstructured grid (.vtu)")
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    if grid is None or grid.GetNumberOfPoints() == 0:
        raise Failure(f"{path}: no points (empty or unreadable grid)")
    return grid


def arrays(data):
    """{name: numpy array (n, ncomp) } for a vtkPointData / vtkCellData."""
    out = {}
    for i in range(data.GetNumberOfArrays()):
        a = data.GetArray(i)
        if a is None:  # a non-numeric array
            continue
        v = vnp.vtk_to_numpy(a).astype(float)
        out[a.GetName()] = v.reshape(len(v), -1)
    return out


def triangles(grid):
    """(triangles (m, 3) point ids, owning cell of each triangle (m,), cell edges (k, 2) point
    ids, skipped cell types). Quads and polygons are split into a fan of triangles; the edges
    are those of the cells, not of the split."""
    n = grid.GetNumberOfCells()
    types = vnp.vtk_to_numpy(grid.GetCellTypesArray()).astype(int)
    cells = grid.GetCells()
    offsets = vnp.vtk_to_numpy(cells.GetOffsetsArray()).astype(np.int64)
    conn = vnp.vtk_to_numpy(cells.GetConnectivityArray()).astype(np.int64)
    sizes = np.diff(offsets)
    corners = {  # cell type -> number of corner nodes (the first ones), or None for all
        VTK_TRIANGLE: 3, VTK_QUADRATIC_TRIANGLE: 3, VTK_BIQUADRATIC_TRIANGLE: 3,
        VTK_QUAD: 4, VTK_QUADRATIC_QUAD: 4, VTK_BIQUADRATIC_QUAD: 4, VTK_PIXEL: 4,
        VTK_POLYGON: None,
    }
    tris, owner, edges, skipped = [], [], [], set()
    ids = np.arange(n)
    for ctype in np.unique(types):
        sel = ids[types == ctype]
        if int(ctype) in (VTK_VERTEX, VTK_LINE):  # drawn by points_and_lines
            continue
        if int(ctype) not in corners:
            skipped.add(int(ctype))
            continue
        k = corners[int(ctype)]
        for size in np.unique(sizes[sel]):  # polygons: one group per vertex count
            s = sel[sizes[sel] == size]
            kk = int(size) if k is None else k
            if kk < 3 or size < kk:
                skipped.add(int(ctype))
                continue
            nodes = conn[offsets[s][:, None] + np.arange(kk)[None, :]]
            if ctype == VTK_PIXEL:  # pixel nodes are 0 1 3 2 around the cell
                nodes = nodes[:, [0, 1, 3, 2]]
            for j in range(1, kk - 1):  # fan from node 0
                tris.append(nodes[:, [0, j, j + 1]])
                owner.append(s)
            for j in range(kk):
                edges.append(nodes[:, [j, (j + 1) % kk]])
    if not tris:
        return np.zeros((0, 3), int), np.zeros(0, int), np.zeros((0, 2), int), skipped
    e = np.sort(np.concatenate(edges), axis=1)
    return np.concatenate(tris), np.concatenate(owner), np.unique(e, axis=0), skipped


def points_and_lines(grid):
    """(vertex point ids (v,), owning cell of each (v,), line point ids (l, 2), owning cell of
    each line (l,)) of the grid's VTK_VERTEX and VTK_LINE cells."""
    types = vnp.vtk_to_numpy(grid.GetCellTypesArray()).astype(int)
    cells = grid.GetCells()
    offsets = vnp.vtk_to_numpy(cells.GetOffsetsArray()).astype(np.int64)
    conn = vnp.vtk_to_numpy(cells.GetConnectivityArray()).astype(np.int64)
    ids = np.arange(len(types))
    v = ids[types == VTK_VERTEX]
    ln = ids[types == VTK_LINE]
    return conn[offsets[v]], v, conn[offsets[ln][:, None] + np.arange(2)[None, :]], ln


class Frame:
    """The parts of one frame merged: points, triangles, point and cell arrays."""

    def __init__(self, files):
        self.files = files
        pts, tris, owner, edges, parts = [], [], [], [], []
        verts, vert_owner, lines, line_owner = [], [], [], []
        npt = ncell = 0
        self.point_data, self.cell_data = {}, {}
        pdatas, cdatas = [], []
        skipped = set()
        for f in files:
            g = read_vtu(f)
            p = vnp.vtk_to_numpy(g.GetPoints().GetData()).astype(float)
            t, o, e, sk = triangles(g)
            skipped |= sk
            v, vo, ln, lo = points_and_lines(g)
            verts.append(v + npt)
            vert_owner.append(vo + ncell)
            lines.append(ln + npt)
            line_owner.append(lo + ncell)
            pts.append(p)
            tris.append(t + npt)
            owner.append(o + ncell)
            edges.append(e + npt)
            pdatas.append(arrays(g.GetPointData()))
            cdatas.append(arrays(g.GetCellData()))
            parts.append((g.GetNumberOfPoints(), g.GetNumberOfCells()))
            npt += g.GetNumberOfPoints()
            ncell += g.GetNumberOfCells()
        if skipped:
            warn(f"cells of VTK type(s) {sorted(skipped)} are not drawn")
        self.points = np.concatenate(pts)
        self.tris = np.concatenate(tris)
        self.owner = np.concatenate(owner)
        self.edges = np.concatenate(edges)
        self.verts, self.vert_owner = np.concatenate(verts), np.concatenate(vert_owner)
        self.lines, self.line_owner = np.concatenate(lines), np.concatenate(line_owner)
        self.npoints, self.ncells = npt, ncell
        self.point_data = merge(pdatas, [p[0] for p in parts])
        self.cell_data = merge(cdatas, [p[1] for p in parts])
        if len(self.tris) + len(self.verts) + len(self.lines) == 0:
            raise Failure(f"{', '.join(files)}: no cells to draw")


def merge(dicts, counts):
    """Concatenate per-part arrays; an array missing from one part is filled with NaN."""
    names = []
    for d in dicts:
        names += [k for k in d if k not in names]
    out = {}
    for name in names:
        ncomp = max(d[name].shape[1] for d in dicts if name in d)
        chunks = []
        for d, c in zip(dicts, counts):
            a = d.get(name)
            if a is None or a.shape[1] != ncomp:
                a = np.full((c, ncomp), np.nan)
            chunks.append(a)
        out[name] = np.concatenate(chunks)
    return out


# --------------------------------------------------------------------------------------------
# The field
# --------------------------------------------------------------------------------------------


def describe(frame):
    def one(d):
        if not d:
            return "(none)"
        return ", ".join(f"{k}[{v.shape[1]}]" if v.shape[1] > 1 else k for k, v in d.items())

    return f"  point arrays: {one(frame.point_data)}\n  cell arrays:  {one(frame.cell_data)}"


def pick_field(frame, spec, cell):
    """(values (n,), label) for FIELD[:component] from the point or cell arrays."""
    name, comp = spec, None
    data = frame.cell_data if cell else frame.point_data
    kind = "cell" if cell else "point"
    if ":" in spec and spec not in data:
        head, tail = spec.rsplit(":", 1)
        if tail.lower() in COMPONENTS or tail.isdigit():
            name, comp = head, tail.lower()
        elif head in data:
            raise Failure(f"unknown component {tail!r} of {kind} array {head!r} "
                          "(use x, y, z, mag or a number)")
    if name not in data:
        other = frame.point_data if cell else frame.cell_data
        hint = ""
        if name in other:
            hint = f" ({name!r} is a {'point' if cell else 'cell'} array: " + \
                   ("drop --cell" if cell else "add --cell") + ")"
        raise Failure(f"no {kind} array {name!r} in {', '.join(frame.files)}{hint}\n"
                      + describe(frame))
    a = data[name]
    ncomp = a.shape[1]
    if comp is None:
        if ncomp == 1:
            return a[:, 0], name
        return np.linalg.norm(a, axis=1), f"|{name}|"
    if comp in ("mag", "magnitude"):
        return np.linalg.norm(a, axis=1), f"|{name}|"
    i = COMPONENTS[comp] if comp in COMPONENTS else int(comp)
    if i >= ncomp:
        raise Failure(f"{kind} array {name!r} has {ncomp} component(s); no component {comp!r}")
    if ncomp == 1:
        return a[:, 0], name
    label = f"{name}_{comp}" if comp in COMPONENTS else f"{name}[{i}]"
    return a[:, i], label


# --------------------------------------------------------------------------------------------
# Drawing
# --------------------------------------------------------------------------------------------


def fmt_time(t):
    if t is None or not math.isfinite(t):
        return None
    a = abs(t)
    if a == 0:
        return "t = 0 s"
    if a >= 1:
        return f"t = {t:.4g} s"
    if a >= 1e-3:
        return f"t = {t * 1e3:.4g} ms"
    return f"t = {t * 1e6:.4g} \u00b5s"


def boundary_edges(tris):
    """Edges used by exactly one triangle, as (k, 2) point ids."""
    e = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    e.sort(axis=1)
    uniq, counts = np.unique(e, axis=0, return_counts=True)
    return uniq[counts == 1]


def discrete_levels(v):
    """The sorted distinct values if v is integer-valued with at most 12 of them, else None."""
    f = v[np.isfinite(v)]
    if f.size == 0 or np.any(f != np.round(f)):
        return None
    u = np.unique(f)
    return u if len(u) <= 12 else None


def frame_files(path, k):
    """(files, time, description) of frame k of a .pvd, or of a .vtu itself."""
    if not os.path.isfile(path):
        raise Failure(f"no such file: {path}")
    if path.lower().endswith(".pvd"):
        frames = read_pvd(path)
        if not -len(frames) <= k < len(frames):
            raise Failure(f"{path} has {len(frames)} frame(s) (0..{len(frames) - 1}); "
                          f"no frame {k}")
        k %= len(frames)
        t, files = frames[k]
        where = f"frame {k}/{len(frames) - 1}"
    else:
        files, t, where = [path], time_from_sibling_pvd(path), None
    for f in files:
        if not os.path.isfile(f):
            raise Failure(f"{path} lists {f}, which does not exist")
    return files, t, where


def main(argv=None):
    ap = argparse.ArgumentParser(
        prog=PROG, description="Draw one output frame (.vtu or a .pvd frame) as a 2D picture.",
        epilog="Example: render_frame.py out/wave_bar/blocks.pvd sxx sxx.png --frame 6 "
               "--units-scale 1e-6 --units MPa --xlim 0 14")
    ap.add_argument("input", help="a .vtu file or a .pvd collection")
    ap.add_argument("field", help="array name, optionally FIELD:x / FIELD:y / FIELD:z / FIELD:mag")
    ap.add_argument("out", help="PNG to write")
    ap.add_argument("--frame", type=int, default=-1,
                    help="time step of a .pvd, 0-based, negative from the end (default: last)")
    ap.add_argument("--cell", action="store_true", help="FIELD is a cell array")
    ap.add_argument("--scale", type=float, default=None,
                    help="draw reference + S x displacement instead of the current positions")
    ap.add_argument("--title", default=None, help="title (the time is appended)")
    ap.add_argument("--units-scale", type=float, default=1.0, help="multiply the values by U")
    ap.add_argument("--units", default="", help="units label for the colour bar")
    ap.add_argument("--cmap", default=None, help="matplotlib colour map")
    ap.add_argument("--clim", type=float, nargs=2, metavar=("LO", "HI"), default=None,
                    help="colour limits (scaled units)")
    ap.add_argument("--xlim", type=float, nargs=2, metavar=("A", "B"), default=None)
    ap.add_argument("--ylim", type=float, nargs=2, metavar=("A", "B"), default=None)
    ap.add_argument("--edges", choices=("auto", "on", "off"), default="auto",
                    help=f"element edges (auto: when <= {EDGE_AUTO_MAX} triangles in view)")
    ap.add_argument("--over", action="append", default=[], metavar="FILE",
                    help="another .vtu or .pvd whose cells are drawn on top as thin lines (repeatable)")
    ap.add_argument("--dpi", type=int, default=130)
    args = ap.parse_args(argv)

    if args.cmap is not None and args.cmap not in plt.colormaps():
        ap.error(f"unknown colour map {args.cmap!r}")
    for lim, name in ((args.xlim, "--xlim"), (args.ylim, "--ylim"), (args.clim, "--clim")):
        if lim is not None and not lim[0] < lim[1]:
            ap.error(f"{name} needs a < b")

    # ---- which file(s), which time
    if args.frame != -1 and not args.input.lower().endswith(".pvd"):
        warn("--frame applies to a .pvd only; ignored")
    files, t, where = frame_files(args.input, args.frame)
    frame = Frame(files)
    over = [Frame(frame_files(o, args.frame)[0]) for o in args.over]
    if over and args.scale is not None:
        warn("--over draws at the current positions, not at the --scale positions")

    values, label = pick_field(frame, args.field, args.cell)
    values = values * args.units_scale

    # ---- positions
    xy = frame.points[:, :2].copy()
    ref_xy = None
    if args.scale is not None:
        disp = frame.point_data.get("displacement")
        if disp is None:
            raise Failure("--scale needs the point array 'displacement'\n" + describe(frame))
        d = np.zeros((frame.npoints, 2))
        d[:, :disp.shape[1] if disp.shape[1] < 2 else 2] = disp[:, :2]
        ref_xy = xy - d
        xy = ref_xy + args.scale * d
    if not np.all(np.isfinite(xy)):
        raise Failure("non-finite point coordinates (or displacements) in the frame")

    tris, owner = frame.tris, frame.owner
    if args.cell:
        tvals = values[owner]
        bad = ~np.isfinite(tvals)
    else:
        bad = ~np.all(np.isfinite(values[tris]), axis=1)
    nbad = int(bad.sum())
    if nbad:
        warn(f"{nbad} triangle(s) with non-finite {label} values are left blank")
    tri = mtri.Triangulation(xy[:, 0], xy[:, 1], tris) if len(tris) else None
    if nbad:
        tri.set_mask(bad)
    finite = values[np.isfinite(values)]
    if finite.size == 0:
        raise Failure(f"{label}: no finite values")
    vmin, vmax = float(finite.min()), float(finite.max())

    # ---- view window and figure shape
    x0, x1 = (args.xlim if args.xlim else (xy[:, 0].min(), xy[:, 0].max()))
    y0, y1 = (args.ylim if args.ylim else (xy[:, 1].min(), xy[:, 1].max()))
    if ref_xy is not None:
        if not args.xlim:
            x0, x1 = min(x0, ref_xy[:, 0].min()), max(x1, ref_xy[:, 0].max())
        if not args.ylim:
            y0, y1 = min(y0, ref_xy[:, 1].min()), max(y1, ref_xy[:, 1].max())
    w, h = max(x1 - x0, 1e-300), max(y1 - y0, 1e-300)
    margin = 0.01 * max(w, h)
    if not args.xlim:
        x0, x1 = x0 - margin, x1 + margin
    if not args.ylim:
        y0, y1 = y0 - margin, y1 + margin
    w, h = x1 - x0, y1 - y0
    aspect = w / h
    wide = aspect > 2.5  # long thin domain: a wide figure, colour bar below
    # Axes size in inches, equal aspect: wide domains get a fixed width (and at least
    # MIN_H of height, by widening the y window), others a height of 3..7 in.
    if wide:
        ax_w, ax_h = 13.0, 13.0 / aspect
        min_h = 0.45
        if ax_h < min_h:
            ax_h = min_h
            if not args.ylim:
                extra = 0.5 * (w * ax_h / ax_w - h)
                y0, y1 = y0 - extra, y1 + extra
            else:
                ax_w = ax_h * aspect
    else:
        ax_h = min(7.0, max(3.0, 7.0 / max(aspect, 1.0)))
        ax_w = ax_h * aspect
        if ax_w < 2.5:  # very tall: keep a readable width
            ax_w = 2.5
            ax_h = min(ax_w / aspect, 12.0)
            ax_w = ax_h * aspect
    left, top, bottom = 0.85, 0.75, 0.6
    if wide:  # colour bar 0.16 in high below the x label, with its own label
        cb_gap, cb_h, cb_lab = 0.55, 0.16, 0.5
        fig_w, fig_h = left + ax_w + 0.35, top + ax_h + cb_gap + cb_h + cb_lab
    else:  # colour bar 0.2 in wide right of the axes, with tick labels and its label
        cb_gap, cb_w, cb_lab = 0.25, 0.2, 1.3
        fig_w, fig_h = left + ax_w + cb_gap + cb_w + cb_lab, top + ax_h + bottom

    # ---- colours
    named = CATEGORIES.get(args.field.split(":")[0]) if args.cell else None
    levels = discrete_levels(values)
    if named is not None and levels is not None and set(levels) <= set(named):
        levels = np.array(sorted(named), float)  # all categories: same colours in every picture
    else:
        named = None
    norm = None
    cmap = args.cmap
    lo, hi = args.clim if args.clim else (vmin, vmax)
    if levels is not None and not args.clim:
        n = len(levels)
        if named is not None and cmap is None:
            cm = mcolors.ListedColormap(CATEGORY_COLOURS[:n])
        else:
            base = plt.get_cmap(cmap or ("coolwarm" if n == 2 else "viridis"))
            cm = mcolors.ListedColormap(base(np.linspace(0, 1, n)) if n > 1 else base([0.5]))
        bounds = np.concatenate([[levels[0] - 0.5], (levels[:-1] + levels[1:]) / 2,
                                 [levels[-1] + 0.5]])
        norm = mcolors.BoundaryNorm(bounds, cm.N)
        cmap = cm
    else:
        signed = lo < 0 < hi and min(-lo, hi) > 0.02 * max(-lo, hi)
        if cmap is None and signed and not args.clim:
            m = max(-lo, hi)
            lo, hi = -m, m
            cmap = "RdBu_r"
        elif cmap is None:
            cmap = "viridis"
        if lo == hi:
            lo, hi = lo - 0.5 * (abs(lo) or 1), hi + 0.5 * (abs(hi) or 1)
        norm = mcolors.Normalize(lo, hi)

    # ---- draw
    fig = plt.figure(figsize=(fig_w, fig_h), dpi=args.dpi)
    if wide:
        ax = fig.add_axes([left / fig_w, (cb_lab + cb_h + cb_gap) / fig_h, ax_w / fig_w,
                           ax_h / fig_h])
        cw = min(0.6 * ax_w, 8.0)
        cax = fig.add_axes([(left + 0.5 * (ax_w - cw)) / fig_w, cb_lab / fig_h, cw / fig_w,
                            cb_h / fig_h])
    else:
        ax = fig.add_axes([left / fig_w, bottom / fig_h, ax_w / fig_w, ax_h / fig_h])
        ch = 0.85 * ax_h
        cax = fig.add_axes([(left + ax_w + cb_gap) / fig_w, (bottom + 0.5 * (ax_h - ch)) / fig_h,
                            cb_w / fig_w, ch / fig_h])
    pc = None
    if len(tris):
        if args.cell:
            pc = ax.tripcolor(tri, facecolors=np.where(bad, 0.0, tvals), cmap=cmap, norm=norm,
                              edgecolors="none", rasterized=True)
        else:
            pc = ax.tripcolor(tri, np.where(np.isfinite(values), values, 0.0), cmap=cmap, norm=norm,
                              shading="gouraud", rasterized=True)
        cx, cy = xy[tris, 0].mean(axis=1), xy[tris, 1].mean(axis=1)
        in_view = (cx >= x0) & (cx <= x1) & (cy >= y0) & (cy <= y1)
        n_view = int(in_view.sum())
        if args.edges == "on" or (args.edges == "auto" and n_view <= EDGE_AUTO_MAX):
            # Thinner and fainter as the edges get denser on the page.
            density = n_view / max(ax_w * ax_h, 1e-6)  # triangles per square inch
            lw = 0.1 if density > 400 else 0.2 if density > 60 else 0.3
            ax.add_collection(matplotlib.collections.LineCollection(
                xy[frame.edges], colors="k", linewidths=lw, alpha=0.3 if density > 60 else 0.4))
    if len(frame.lines):
        # A cell field colours its segment; a point field the segment's mean of its two ends.
        lv = values[frame.line_owner] if args.cell else values[frame.lines].mean(axis=1)
        lw = 0.4 if len(frame.lines) > 5000 else 0.8
        lc = matplotlib.collections.LineCollection(xy[frame.lines], cmap=cmap, norm=norm, linewidths=lw)
        lc.set_array(np.where(np.isfinite(lv), lv, np.nan))
        ax.add_collection(lc)
        pc = pc or lc
    if len(frame.verts):
        vv = values[frame.vert_owner] if args.cell else values[frame.verts]
        vv = np.where(np.isfinite(vv), vv, np.nan)
        radius = frame.point_data.get("radius")
        if radius is not None:  # discs at their size on the page (units="xy": data units)
            d = 2 * radius[frame.verts, 0]
            ec = matplotlib.collections.EllipseCollection(
                d, d, np.zeros_like(d), units="xy", offsets=xy[frame.verts],
                offset_transform=ax.transData, cmap=cmap, norm=norm, rasterized=True)
            ec.set_array(vv)
            ax.add_collection(ec)
            pc = pc or ec
        else:
            pc = pc or ax.scatter(xy[frame.verts, 0], xy[frame.verts, 1], c=vv, s=2, cmap=cmap, norm=norm,
                                  linewidths=0, rasterized=True)
    for o in over:  # other series on top: their segments and triangle edges, thin and dark
        oxy = o.points[:, :2]
        segs = [oxy[o.lines], oxy[o.edges]]
        ax.add_collection(matplotlib.collections.LineCollection(
            np.concatenate(segs), colors="k", linewidths=0.3, alpha=0.6))
    if ref_xy is not None and len(tris):
        segs = ref_xy[boundary_edges(tris)]
        ax.add_collection(matplotlib.collections.LineCollection(
            segs, colors="0.3", linewidths=0.7, linestyles=(0, (3, 2)),
            label="reference outline"))
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")

    cb_label = label + (f" [{args.units}]" if args.units else "")
    cb = fig.colorbar(pc, cax=cax, orientation="horizontal" if wide else "vertical")
    cb.set_label(cb_label)
    if levels is not None and not args.clim:
        cb.set_ticks(levels)
        if named is not None:
            cb.set_ticklabels([f"{int(v)} {named[int(v)]}" for v in levels])
        else:
            cb.set_ticklabels([f"{v:g}" for v in levels])

    head = args.title if args.title is not None else \
        f"{label} ({'cell' if args.cell else 'point'} data)"
    tstr = fmt_time(t)
    if tstr:
        head += f",  {tstr}"
    if args.scale is not None:
        head += f",  displacement \u00d7 {args.scale:g}"
    u = f" {args.units}" if args.units else ""
    tiny = 1e-12 * max(abs(vmin), abs(vmax))  # print -4.6e-81 next to -89.7 as 0
    rmin, rmax = (0.0 if abs(v) < tiny else v for v in (vmin, vmax))
    sub = [", ".join(os.path.basename(f) for f in files)]
    if where:
        sub.append(where)
    sub.append(f"{frame.npoints} points, {frame.ncells} cells")
    sub.append(f"range {rmin:.4g} .. {rmax:.4g}{u}")
    ax.set_title(head + "\n" + "   ".join(sub), fontsize=10, loc="left")

    out_dir = os.path.dirname(os.path.abspath(args.out))
    try:
        os.makedirs(out_dir, exist_ok=True)
        fig.savefig(args.out, dpi=args.dpi, bbox_inches="tight", pad_inches=0.1)
    except OSError as e:
        raise Failure(f"cannot write {args.out}: {e}")
    plt.close(fig)
    print(f"{args.out}: {label} {'cell' if args.cell else 'point'} data from "
          f"{', '.join(files)}" + (f" ({tstr})" if tstr else "")
          + f", range {vmin:.6g} .. {vmax:.6g}{u}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except Failure as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        sys.exit(1)
