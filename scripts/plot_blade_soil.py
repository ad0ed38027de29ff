#!/usr/bin/python3
"""Figures of case D (blade_soil) like the paper's 18, 19 and 20, from a run's output folder.

    /usr/bin/python3 scripts/plot_blade_soil.py OUT [OUT2 ...] [--labels a,b,...] [--png PREFIX]

- OUT/blade_soil_displacement.png: P1-P3 vertical displacement against time (figure 19), with the
  paper's points (docs/cases.md D: P1 rises from 3.9 s to a peak of 0.62 m at 20 s, then drops to
  -0.27 m at 30 s);
- OUT/blade_soil_p4.png: P4 bulk stress against time (figure 20), with the paper's -0.11 MPa at
  27.5 s;
- OUT/blade_soil_force.png: the soil's push on the blade (x and y);
- OUT/blade_soil_snapshots.png: particles coloured by plastic strain, with the blade, at the
  frames nearest 2, 6, 11 s and the last (figure 18), read with VTK's own reader.
With several folders the time histories of all are drawn on the figures of the first (to compare
the speed options).
"""
import argparse
import csv
import os
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import vtk  # noqa: E402
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    head = rows[0]
    data = np.array([r for r in rows[1:] if len(r) == len(head)], dtype=float)  # a running case may be mid-line
    return {h: data[:, i] for i, h in enumerate(head)}


def read_vtu(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def series(out, name):
    """{time: file} of one .pvd series."""
    return {float(ds.get("timestep")): os.path.join(out, ds.get("file"))
            for ds in ET.parse(os.path.join(out, name)).getroot().iter("DataSet")}


def frames(out):
    """(time, particle file, blade file) from the soil's and the blade's .pvd series."""
    soil, blade = series(out, "particles.pvd"), series(out, "blocks.pvd")
    return [(t, soil[t], blade[t]) for t in sorted(soil) if t in blade]


def snapshots(out, png):
    fr = frames(out)
    want = [2, 6, 11, fr[-1][0]]
    picks = []
    for w in want:
        k = min(range(len(fr)), key=lambda i: abs(fr[i][0] - w))
        if k not in picks:
            picks.append(k)
    fig, axes = plt.subplots(len(picks), 1, figsize=(6.5, 2.6 * len(picks)), squeeze=False)
    for ax, k in zip(axes[:, 0], picks):
        t, pf, bf = fr[k]
        p, b = read_vtu(pf), read_vtu(bf)
        xy = vtk_to_numpy(p.GetPoints().GetData())[:, :2]
        g = vtk_to_numpy(p.GetPointData().GetArray("plastic_strain"))
        sc = ax.scatter(xy[:, 0], xy[:, 1], c=g, s=1.0, cmap="viridis", vmin=0, vmax=max(0.05, np.percentile(g, 99)))
        bxy = vtk_to_numpy(b.GetPoints().GetData())[:, :2]
        cells = vtk_to_numpy(b.GetCells().GetData()).reshape(-1, 4)[:, 1:]
        ax.tripcolor(bxy[:, 0], bxy[:, 1], cells, np.zeros(len(cells)), cmap="Greys", vmin=-1, vmax=1)
        ax.set_aspect("equal")
        ax.set_xlim(-0.6, 3.1)
        ax.set_ylim(-0.05, 1.8)
        ax.set_title(f"t = {t:.2f} s: particles coloured by plastic shear strain; blade in grey", fontsize=9)
        fig.colorbar(sc, ax=ax, fraction=0.02)
    fig.tight_layout()
    fig.savefig(png, dpi=130)
    plt.close(fig)


def save(fig, ax, ylabel, title, png):
    ax.set_xlabel("t (s)")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    if title:
        ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(png, dpi=130)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("outs", nargs="+")
    ap.add_argument("--labels", default="")
    ap.add_argument("--png", default="", help="prefix of the PNGs (default OUT/blade_soil)")
    a = ap.parse_args()
    labels = a.labels.split(",") if a.labels else [os.path.basename(o.rstrip("/")) for o in a.outs]
    prefix = a.png or os.path.join(a.outs[0], "blade_soil")
    runs = [read_csv(os.path.join(o, "monitors.csv")) for o in a.outs]

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for m, lab in zip(runs, labels):
        for k, ls in (("P1", "-"), ("P2", "--"), ("P3", ":")):
            ax.plot(m["t"], m[k + ".uy"], ls, label=f"{k} {lab}" if len(runs) > 1 else k)
    ax.plot([3.9, 20, 30], [0, 0.62, -0.27], "ko", label="paper P1: rise 3.9 s, peak 0.62 m at 20 s, -0.27 m")
    save(fig, ax, "vertical displacement (m)", "Case D: top surface P1 (x=1.0), P2 (1.5), P3 (2.0) (paper fig. 19)",
         prefix + "_displacement.png")

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for m, lab in zip(runs, labels):
        ax.plot(m["t"], m["P4.p"] / 1e6, label=lab)
    ax.plot([27.5], [-0.11], "ko", label="paper: -0.11 MPa at 27.5 s")
    save(fig, ax, "bulk stress at P4 (MPa)", "Case D: bulk stress at P4 (x=2.9, y=0.1) (paper fig. 20)", prefix + "_p4.png")

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for m, lab in zip(runs, labels):
        ax.plot(m["t"], m["blade.fx"] / 1e3, label=f"fx {lab}")
        ax.plot(m["t"], m["blade.fy"] / 1e3, "--", label=f"fy {lab}")
    save(fig, ax, "soil force on the blade (kN per m)", "", prefix + "_force.png")

    if os.path.exists(os.path.join(a.outs[0], "particles.pvd")):
        snapshots(a.outs[0], prefix + "_snapshots.png")


if __name__ == "__main__":
    main()
