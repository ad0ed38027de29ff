#!/usr/bin/python3
"""One figure per case with every model on it (the paper's figures 9, 10, 13, 15 and 16).

Usage: /usr/bin/python3 scripts/plot_models.py CASE OUT.png RUN_DIR [RUN_DIR ...]
Each RUN_DIR is a finished run of CASE (summary.json names its model). The reference (closed form,
CHOLMOD) is taken from the first run that has it.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from compare_models import stress_strain  # the axial strain and mean stress of a case B run

STYLE = {"fem": ("k", "-"), "regular": ("tab:blue", "--"), "cross": ("tab:orange", "-."), "random": ("tab:green", ":"),
         "cross_delta_r": ("tab:red", "-."), "random_even": ("tab:olive", "-")}


def style(s):
    """Line colour and style of a run; the FEM model of a second scene of the case (the cross mesh) is purple."""
    c, ls = STYLE.get(s["model"], ("gray", "-"))
    return (c if s["scene"] == s["case"] or s["model"] != "fem" else "tab:purple"), ls


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else {}


def runs(dirs):
    out = []
    for d in dirs:
        with open(os.path.join(d, "summary.json")) as f:
            out.append((d, json.load(f)))
    return out


MAIN_ERROR = {"gravity_column": "uy_rel_l2_ref", "wave_bar": "velocity_rel_l2"}


def label(s):
    e = s.get("errors", {})
    key = MAIN_ERROR.get(s["case"])
    key = key if key in e else None
    count = s["particles"] or s["elements"]
    what = "particles" if s["particles"] else "elements"
    scene = "" if s["scene"] == s["case"] else f"{s['scene']}: "
    return f"{scene}{s['model']} ({count} {what})" + (f", {key} {100 * e[key]:.2f}%" if key else "")


def gravity_column(rs, ax):
    for d, s in rs:
        p = read_csv(os.path.join(d, "profile.csv"))
        c, ls = style(s)
        ax[0].plot(p["y"], [1e3 * u for u in p["uy"]], color=c, ls=ls, marker="o", ms=3, label=label(s))
        ax[1].plot(p["y"], [1e-6 * v for v in p["syy"]], color=c, ls=ls, marker="o", ms=3, label=s["model"])
    ref = next((os.path.join(d, "profile_reference.csv") for d, _ in rs
                if os.path.exists(os.path.join(d, "profile_reference.csv"))), None)
    if ref:
        r = read_csv(ref)
        ax[0].plot(r["y"], [1e3 * u for u in r["uy_closed"]], color="r", lw=1, label="closed form")
        ax[0].plot(r["y"], [1e3 * u for u in r["uy_ref"]], color="m", lw=1, ls="--", label="CHOLMOD fine mesh")
        ax[1].plot(r["y"], [1e-6 * v for v in r["syy_closed"]], color="r", lw=1, label="closed form")
    ax[0].set(xlabel="height y (m)", ylabel="u_y (mm)", title="Fig. 9: vertical displacement on x = 10 m")
    ax[1].set(xlabel="height y (m)", ylabel="sigma_yy (MPa)", title="Fig. 10: vertical stress on x = 10 m")


def wave_bar(rs, ax):
    for d, s in rs:
        m = read_csv(os.path.join(d, "monitors.csv"))
        c, ls = style(s)
        t = [1e3 * v for v in m["t"]]
        ax[0].plot(t, m["x10.vx"], color=c, ls=ls, label=label(s))
        ax[1].plot(t, [1e-6 * v for v in m["x10.sxx"]], color=c, ls=ls, label=s["model"])
    ref = next((os.path.join(d, "reference.csv") for d, _ in rs if os.path.exists(os.path.join(d, "reference.csv"))), None)
    if ref:
        r = read_csv(ref)
        ax[0].plot([1e3 * v for v in r["t"]], r["vx"], color="r", lw=1, label="1D closed form")
        ax[1].plot([1e3 * v for v in r["t"]], [1e-6 * v for v in r["sxx"]], color="r", lw=1, label="1D closed form")
    ax[0].set(xlabel="t (ms)", ylabel="v_x (m/s)", title="Fig. 15: velocity at x = 10 m")
    ax[1].set(xlabel="t (ms)", ylabel="sigma_xx (MPa)", title="Fig. 16: stress at x = 10 m")


def uniaxial_compression(rs, ax):
    for d, s in rs:
        strain, stress = stress_strain(d)
        c, ls = style(s)
        v = s.get("values", {})
        ax[0].plot(1e3 * strain, 1e-6 * stress, color=c, ls=ls,
                   label=f"{label(s)}: plateau {v.get('plateau_stress_mpa', float('nan')):.2f} MPa")
    ax[0].set(xlabel="axial strain (1e-3)", ylabel="mean axial stress (MPa)", title="Fig. 13: stress-strain")


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    case, png, dirs = sys.argv[1], sys.argv[2], sys.argv[3:]
    rs = runs(dirs)
    panels = 1 if case == "uniaxial_compression" else 2  # case B has one figure, the others two
    fig, ax = plt.subplots(1, panels, figsize=(6.5 * panels, 5), squeeze=False)
    ax = ax[0]
    {"gravity_column": gravity_column, "wave_bar": wave_bar, "uniaxial_compression": uniaxial_compression}[case](rs, ax)
    for a in ax:
        if a.has_data():
            a.grid(alpha=0.3)
            a.legend(fontsize=8)
    fig.suptitle(f"{case}: every model")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    print(f"plot_models: wrote {png}")


if __name__ == "__main__":
    main()
