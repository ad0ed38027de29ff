#!/usr/bin/python3
"""The figures of case E (contact burst, paper figs. 22-24) from a finished contact_burst run.

Usage:
    /usr/bin/python3 scripts/plot_contact_burst.py <outdir>

Writes into <outdir>:
    contact_burst_pressure.png  pressure (minus the mean stress) on the particles at their current
                                positions in the frames nearest 1.1 ms and 3.6 ms (fig. 22), the
                                paper's crater (1.4 m across, 0.35 m deep) drawn dashed, this
                                run's crater particles outlined;
    contact_burst.png           P1-P3 horizontal displacement against time, the paper's start of
                                motion of P1 (0.46 ms) marked (fig. 23); P4-P6 pressure against
                                time with the paper's peaks (1369, 931.8, 699.6 MPa) marked (fig. 24).
Reads monitors.csv, summary.json and particles.pvd (frames read with VTK's own XML reader).
"""

import json
import os
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import vtk  # noqa: E402
from vtk.util import numpy_support as vnp  # noqa: E402

PAPER_PEAKS = {"P4": 1369.0, "P5": 931.8, "P6": 699.6}  # MPa
PAPER_P1_START = 0.46e-3  # s
PAPER_CRATER = (1.4, 0.35)  # m: top diameter, depth


def read_frame(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    g = r.GetOutput()
    pts = vnp.vtk_to_numpy(g.GetPoints().GetData())
    pd = g.GetPointData()
    arrays = {pd.GetArrayName(i): vnp.vtk_to_numpy(pd.GetArray(i)) for i in range(pd.GetNumberOfArrays())}
    return pts, arrays


def frames(outdir):
    root = ET.parse(os.path.join(outdir, "particles.pvd")).getroot()
    return [(float(d.get("timestep")), os.path.join(outdir, d.get("file"))) for d in root.iter("DataSet")]


def pressure_figure(outdir, summary):
    fr = frames(outdir)
    wanted = [1.1e-3, 3.6e-3]
    picks = [min(fr, key=lambda f: abs(f[0] - t)) for t in wanted]
    fig, axes = plt.subplots(len(picks), 1, figsize=(11, 3.4 * len(picks)))
    centre = 4.0
    for ax, (t, path) in zip(np.atleast_1d(axes), picks):
        pts, a = read_frame(path)
        p = -a["mean_stress"] / 1e6
        sc = ax.scatter(pts[:, 0], pts[:, 1], c=p, s=0.3, cmap="RdBu_r", vmin=-50, vmax=50, rasterized=True)
        fig.colorbar(sc, ax=ax, label="pressure (MPa), clipped at +-50")
        th = np.linspace(np.pi, 2 * np.pi, 100)
        ax.plot(centre + PAPER_CRATER[0] / 2 * np.cos(th), 2 + PAPER_CRATER[1] * np.sin(th), "k--", lw=1,
                label="paper's crater at 3.6 ms (1.4 m x 0.35 m)")
        ax.set_xlim(0, 8)
        ax.set_ylim(0, 2.6)
        ax.set_aspect("equal")
        ax.set_title(f"t = {t * 1e3:.2f} ms")
        ax.legend(loc="lower right", fontsize=8)
    v = summary.get("values", {})
    fig.suptitle(f"contact burst: crater {v.get('crater_diameter_m', float('nan')):.2f} m across, "
                 f"{v.get('crater_depth_m', float('nan')):.2f} m deep (paper 1.4 m, 0.35 m)")
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "contact_burst_pressure.png"), dpi=130)


def history_figure(outdir, summary):
    m = np.genfromtxt(os.path.join(outdir, "monitors.csv"), delimiter=",", names=True)
    t = m["t"] * 1e3
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 4.5))
    for k in ("P1", "P2", "P3"):
        a1.plot(t, m[k + "ux"] * 1e3, label=k)
    a1.axvline(PAPER_P1_START * 1e3, color="k", ls="--", lw=1, label="paper: P1 starts at 0.46 ms")
    v = summary.get("values", {})
    if "p1_start_ms" in v:
        a1.axvline(v["p1_start_ms"], color="C0", ls=":", lw=1, label=f"P1 starts here: {v['p1_start_ms']:.3f} ms")
    a1.set_xlabel("t (ms)")
    a1.set_ylabel("horizontal displacement (mm)")
    a1.set_title("P1-P3 on the surface, 1, 2, 3 m right of the centre (fig. 23)")
    a1.legend(fontsize=8)
    for i, k in enumerate(("P4", "P5", "P6")):
        a2.plot(t, -m[k + "p"] / 1e6, color=f"C{i}", label=f"{k} (peak {v.get('peak_pressure_' + k.lower() + '_mpa', 0):.0f} MPa)")
        a2.axhline(PAPER_PEAKS[k], color=f"C{i}", ls="--", lw=1, label=f"paper peak {PAPER_PEAKS[k]} MPa")
    a2.set_xlabel("t (ms)")
    a2.set_ylabel("pressure (MPa)")
    a2.set_title("P4-P6 at 0.3, 0.45, 0.6 m below the charge (fig. 24)")
    a2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "contact_burst.png"), dpi=130)


def main(argv):
    if len(argv) != 2:
        print(__doc__)
        return 2
    outdir = argv[1]
    try:
        with open(os.path.join(outdir, "summary.json")) as f:
            summary = json.load(f)
    except OSError:
        summary = {}
    history_figure(outdir, summary)
    if os.path.exists(os.path.join(outdir, "particles.pvd")):
        pressure_figure(outdir, summary)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
