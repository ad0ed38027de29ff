#!/usr/bin/python3
"""Draw the paper's figures for one finished case run, with the reference drawn in.

Usage:
    /usr/bin/python3 scripts/plot_case.py <case> <outdir>

Writes <outdir>/<case>.png. scripts/make-figures.sh calls it after the runs it makes; the case
executables draw nothing.
Needs only numpy and matplotlib (Debian's /usr/bin/python3); draws with the Agg backend.

Cases:
    gravity_column        vertical displacement and vertical stress against height on x = 10 m
                          (paper figs. 9 and 10): model, closed form, fine-mesh FEM reference.
    wave_bar              velocity and sigma_xx against time at x = 10 m (figs. 15 and 16):
                          model and 1D closed form.
    uniaxial_compression  mean axial stress against axial strain (fig. 13), with the plane-strain
                          elastic slope, the Mohr-Coulomb strength and the peak marked.
    anything else         every monitor column against time, in a grid (e.g. cdem_run).

Files read from <outdir>: monitors.csv (required), summary.json, scene_resolved.json and the
case's own CSVs (profile.csv, profile_reference.csv, reference.csv). A missing optional file
gives a warning on stderr and a plot of what exists. Exit status: 0 when a PNG was written,
1 when <outdir> or monitors.csv is missing (or the PNG cannot be written), 2 on bad usage.
"""

import json
import math
import os
import sys
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

G = 9.81  # m/s^2, the project's gravity


# --------------------------------------------------------------------------------------------
# Reading
# --------------------------------------------------------------------------------------------


def warn(msg):
    print(f"plot_case.py: warning: {msg}", file=sys.stderr)


def read_csv(path, required=False):
    """Read a CSV with a one-line header into {column: array}; None (with a warning) if absent."""
    if not os.path.isfile(path):
        if not required:
            warn(f"{path} is missing; plotting without it")
        return None
    try:
        with open(path) as f:
            header = f.readline().strip().split(",")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # an empty file is reported below
            data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except (OSError, ValueError) as e:
        warn(f"cannot read {path} ({e}); plotting without it")
        return None
    if data.size == 0:
        warn(f"{path} has no data rows")
        return {h: np.array([]) for h in header}
    if data.shape[1] != len(header):
        warn(f"{path}: {len(header)} header names but {data.shape[1]} columns; plotting without it")
        return None
    return {h: data[:, i] for i, h in enumerate(header)}


def read_json(path):
    if not os.path.isfile(path):
        warn(f"{path} is missing; plotting without it")
        return None
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        warn(f"cannot read {path} ({e}); plotting without it")
        return None


class Run:
    """Everything a plot may use from one output folder."""

    def __init__(self, case, outdir, monitors):
        self.case = case
        self.outdir = outdir
        self.monitors = monitors  # dict or None
        self.summary = read_json(os.path.join(outdir, "summary.json")) or {}
        self._scene = None

    def csv(self, name):
        return read_csv(os.path.join(self.outdir, name))

    def scene(self):
        if self._scene is None:
            self._scene = read_json(os.path.join(self.outdir, "scene_resolved.json")) or {}
        return self._scene

    def errors(self):
        return self.summary.get("errors") or {}

    def values(self):
        return self.summary.get("values") or {}

    def label(self):
        """Short description of the model, e.g. 'FEM, 800 elements'."""
        s = self.summary
        parts = [str(s["model"]).upper() if "model" in s else "model"]
        for key in ("particles", "elements"):
            if s.get(key):
                parts.append(f"{s[key]} {key}")
        if s.get("level"):
            parts.append(f"level {s['level']}")
        return ", ".join(parts)

    def legend(self):
        return f"model ({self.label()})" if self.summary else "model"

    def title(self, what):
        scene = self.summary.get("scene")
        name = scene if scene and scene != self.case else self.case
        return f"{name}: {what} ({self.label()})"

    def monitor(self, *columns):
        """The t column and the named monitor columns, or None if any is missing."""
        m = self.monitors
        if not m or "t" not in m or any(c not in m for c in columns):
            missing = [c for c in ("t",) + columns if not m or c not in m]
            warn(f"monitors.csv lacks column(s) {', '.join(missing)}")
            return None
        return [m["t"]] + [m[c] for c in columns]


def pct(x):
    return f"{100 * x:.2f}%"


def fmt_errors(errors, names):
    """'name 1.23%, ...' for the keys present."""
    return ", ".join(f"{label} {pct(errors[k])}" for k, label in names if k in errors)


# --------------------------------------------------------------------------------------------
# Case A: gravity column (figures 9 and 10)
# --------------------------------------------------------------------------------------------


def closed_form_column(run):
    """Closed form from the resolved scene, when profile_reference.csv is missing."""
    scene = run.scene()
    try:
        mat = next(iter(scene["materials"].values()))
        rect = scene["blocks"][0]["mesh"]["rectangle"]
        rho, E, nu = mat["rho"], mat["E"], mat["nu"]
        y0, H = rect["origin"][1], rect["size"][1]
    except (KeyError, IndexError, StopIteration, TypeError):
        warn("no scene to compute the closed form from; drawing the model only")
        return None
    y = np.linspace(0, H, 81)
    return {
        "y": y + y0,
        "uy_closed": -rho * G * (1 - nu**2) / E * (H * y - y**2 / 2),
        "syy_closed": -rho * G * (H - y),
    }


def profile_from_monitors(run):
    """Final values at the monitor points, when profile.csv is missing."""
    m = run.monitors
    if not m or "t" not in m or len(m["t"]) == 0:
        return None
    points = sorted({c.rsplit(".", 1)[0] for c in m if c.endswith(".uy") and c[:-3] + ".syy" in m})
    scene_points = {p.get("name"): p.get("at") for p in run.scene().get("monitors", {}).get("points", [])}
    ys, uy, syy = [], [], []
    for p in points:
        at = scene_points.get(p)
        if not at:
            continue
        ys.append(at[1])
        uy.append(m[p + ".uy"][-1])
        syy.append(m[p + ".syy"][-1])
    if not ys:
        return None
    warn("using the final monitor values instead of profile.csv")
    order = np.argsort(ys)
    return {"y": np.array(ys)[order], "uy": np.array(uy)[order], "syy": np.array(syy)[order]}


def plot_gravity_column(run):
    prof = run.csv("profile.csv") or profile_from_monitors(run)
    ref = run.csv("profile_reference.csv") or closed_form_column(run)
    if prof is None and ref is None:
        raise ValueError("no profile, no reference and no monitor heights to plot against")
    err = run.errors()
    level = run.values().get("reference_level")
    ref_name = "fine-mesh FEM, CHOLMOD" + (f" (level {level:g})" if level is not None else "")

    fig, axes = plt.subplots(1, 2, figsize=(12, 5), constrained_layout=True)
    panels = [
        (axes[0], "uy", 1e3, "Vertical displacement $u_y$ (mm)", "Fig. 9: vertical displacement on x = 10 m",
         [("uy_rel_l2", "closed form"), ("uy_rel_l2_ref", "reference")]),
        (axes[1], "syy", 1e-6, r"Vertical stress $\sigma_{yy}$ (MPa, tension +)",
         "Fig. 10: vertical stress on x = 10 m", [("sigma_yy_rel_l2", "closed form")]),
    ]
    for ax, q, scale, ylabel, title, err_keys in panels:
        e_closed = err.get(err_keys[0][0])
        e_ref = err.get(err_keys[1][0]) if len(err_keys) > 1 else None
        if ref and q + "_closed" in ref:
            lab = "closed form (plane strain, sides free)"
            if e_closed is not None:
                lab += f"\n  model rel. L2 error {pct(e_closed)}"
            ax.plot(ref["y"], ref[q + "_closed"] * scale, "-", color="C0", lw=1.8, label=lab)
        if ref and q + "_ref" in ref:
            lab = ref_name
            if e_ref is not None:
                lab += f"\n  model rel. L2 error {pct(e_ref)}"
            ax.plot(ref["y"], ref[q + "_ref"] * scale, "--", color="k", lw=1.4, label=lab)
        if prof and q in prof:
            ax.plot(prof["y"], prof[q] * scale, "o", ms=5, mfc="none", mec="C3", mew=1.3,
                    label=run.legend())
        ax.set_xlabel("Height y (m)")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="upper right" if q == "uy" else "lower right", fontsize=9)
    summary = fmt_errors(err, [("uy_rel_l2", "u_y vs closed"), ("uy_rel_l2_ref", "u_y vs reference"),
                               ("sigma_yy_rel_l2", "sigma_yy vs closed")])
    fig.suptitle(run.title("elastic column under gravity") + (f"\nrel. L2 errors: {summary}" if summary else ""))
    return fig


# --------------------------------------------------------------------------------------------
# Case C: wave in a bar (figures 15 and 16)
# --------------------------------------------------------------------------------------------


def plot_wave_bar(run):
    cols = run.monitor("x10.vx", "x10.sxx")
    if cols is None:
        raise ValueError("monitors.csv lacks x10.vx / x10.sxx")
    t, vx, sxx = cols
    ref = run.csv("reference.csv")
    err, val = run.errors(), run.values()

    fig, axes = plt.subplots(1, 2, figsize=(12, 5), constrained_layout=True)
    panels = [
        (axes[0], vx, "vx", 1.0, "Velocity $v_x$ (m/s)", "Fig. 15: velocity at x = 10 m"),
        (axes[1], sxx, "sxx", 1e-6, r"Stress $\sigma_{xx}$ (MPa, tension +)", "Fig. 16: $\\sigma_{xx}$ at x = 10 m"),
    ]
    for ax, y, q, scale, ylabel, title in panels:
        if ref and q in ref:
            c = val.get("wave_speed_m_s")
            lab = "1D closed form" + (f" (c = {c:.0f} m/s)" if c else "")
            ax.plot(ref["t"] * 1e3, ref[q] * scale, "-", color="k", lw=1.4, label=lab)
        ax.plot(t * 1e3, y * scale, "-", color="C3", lw=1.2, alpha=0.9, label=run.legend())
        ax.set_xlabel("Time t (ms)")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.grid(alpha=0.3)
        ax.legend(loc="center right", fontsize=9)
    if "peak_stress_mpa" in val:
        ref_peak = val.get("peak_stress_ref_mpa")
        txt = f"peak |$\\sigma_{{xx}}$| {val['peak_stress_mpa']:.1f} MPa"
        if ref_peak is not None:
            txt += f"\n(closed form {ref_peak:.1f} MPa)"
        axes[1].text(0.03, 0.05, txt, transform=axes[1].transAxes, fontsize=9, va="bottom")
    if "arrival_time_s" in val:
        ref_arr = val.get("arrival_time_ref_s")
        txt = f"half-amplitude arrival {val['arrival_time_s'] * 1e3:.3f} ms"
        if ref_arr is not None:
            txt += f"\n(closed form {ref_arr * 1e3:.3f} ms)"
        axes[0].text(0.03, 0.95, txt, transform=axes[0].transAxes, fontsize=9, va="top")
    summary = fmt_errors(err, [("velocity_rel_l2", "velocity rel. L2"), ("peak_stress_rel", "peak stress"),
                               ("arrival_time_rel", "arrival time")])
    fig.suptitle(run.title("half-sine pulse in a bar") + (f"\nerrors: {summary}" if summary else ""))
    return fig


# --------------------------------------------------------------------------------------------
# Case B: uniaxial compression (figure 13)
# --------------------------------------------------------------------------------------------


def sample_size(run):
    """(width, height) of the sample from scene_resolved.json, or None."""
    try:
        rect = run.scene()["blocks"][0]["mesh"]["rectangle"]
        width, height = float(rect["size"][0]), float(rect["size"][1])
        if rect.get("pattern") == "cross":
            cells = rect["cells"]
            height = cells[1] * (width / cells[0]) * math.sqrt(3) / 2
        return width, height, rect.get("pattern", "?")
    except (KeyError, IndexError, TypeError, ValueError):
        return None


def plot_uniaxial_compression(run):
    cols = run.monitor("top.ry", "top.uy")
    if cols is None:
        raise ValueError("monitors.csv lacks top.ry / top.uy")
    _, ry, uy = cols
    size = sample_size(run)
    val = run.values()
    fig, ax = plt.subplots(figsize=(8, 6), constrained_layout=True)

    if size is None:
        # Without the geometry we can only draw force against displacement.
        warn("no sample size in scene_resolved.json; drawing the top reaction against displacement")
        ax.plot(-uy * 1e3, -ry * 1e-3, "-", color="C3", lw=1.5, label=run.legend())
        ax.set_xlabel("Top displacement, downward (mm)")
        ax.set_ylabel("Top reaction, compression + (kN)")
        ax.legend()
        ax.grid(alpha=0.3)
        fig.suptitle(run.title("uniaxial compression"))
        return fig

    width, height, pattern = size
    strain = -uy / height
    stress = -ry / width * 1e-6  # MPa, compression positive
    ax.plot(strain * 1e3, stress, "-", color="C3", lw=1.5, label=run.legend())

    smax = max(float(np.max(stress)) if stress.size else 1.0, val.get("mohr_coulomb_ucs_mpa", 0))
    emax = float(np.max(strain)) if strain.size else 1e-3
    if "plane_strain_modulus_gpa" in val:
        Ep = val["plane_strain_modulus_gpa"] * 1e3  # MPa
        e_line = np.array([0.0, min(emax, 1.1 * smax / Ep)])
        lab = f"plane-strain elastic slope E/(1-$\\nu^2$) = {val['plane_strain_modulus_gpa']:.1f} GPa"
        if "elastic_slope_gpa" in val:
            lab += f"\n  (model's measured slope {val['elastic_slope_gpa']:.2f} GPa)"
        ax.plot(e_line * 1e3, Ep * e_line, "--", color="k", lw=1.2, label=lab)
    if "mohr_coulomb_ucs_mpa" in val:
        ax.axhline(val["mohr_coulomb_ucs_mpa"], ls=":", color="C0", lw=1.5,
                   label=f"Mohr-Coulomb UCS = {val['mohr_coulomb_ucs_mpa']:.2f} MPa")
    if "peak_stress_mpa" in val:
        pk, pe = val["peak_stress_mpa"], val.get("peak_strain")
        if pe is not None:
            ax.plot([pe * 1e3], [pk], "v", color="C3", ms=8, zorder=5)
            ax.annotate(f"peak {pk:.2f} MPa\nat $\\varepsilon$ = {pe * 1e3:.3f}e-3",
                        xy=(pe * 1e3, pk), xytext=(0.45, 0.55), textcoords="axes fraction",
                        arrowprops=dict(arrowstyle="->", color="0.3"), fontsize=10)
    ax.set_xlim(left=0)
    ax.set_ylim(0, 1.15 * smax)
    ax.set_xlabel(r"Axial strain $\varepsilon = -u_y^{top}/H$ ($10^{-3}$)")
    ax.set_ylabel(r"Mean axial stress $-R_y^{top}/W$ (MPa, compression +)")
    ax.set_title(f"Fig. 13: stress-strain, {pattern} mesh, W = {width * 1e3:.1f} mm, H = {height * 1e3:.1f} mm")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize=9)
    fig.suptitle(run.title("uniaxial compression"))
    return fig


# --------------------------------------------------------------------------------------------
# Any other case: every monitor column against time
# --------------------------------------------------------------------------------------------

UNITS = {"ux": "m", "uy": "m", "vx": "m/s", "vy": "m/s", "sxx": "Pa", "syy": "Pa", "sxy": "Pa",
         "p": "Pa", "pressure": "Pa", "bulk": "Pa", "rx": "N", "ry": "N", "x": "m", "y": "m"}


def si_scale(values, unit):
    """(factor, unit label) so that factor * values reads without an offset, e.g. (1e3, 'mm')."""
    peak = float(np.nanmax(np.abs(values))) if np.size(values) else 0.0
    if not np.isfinite(peak) or peak == 0:
        return 1.0, unit
    k = int(math.floor(math.log10(peak) / 3))
    k = max(-3, min(3, k))
    if k == 0:
        return 1.0, unit
    prefixes = {-3: "n", -2: "\u00b5", -1: "m", 1: "k", 2: "M", 3: "G"}
    if unit:
        return 10.0 ** (-3 * k), prefixes[k] + unit
    return 10.0 ** (-3 * k), f"\u00d710$^{{{3 * k}}}$"


def plot_generic(run):
    m = run.monitors or {}
    columns = [c for c in m if c != "t"]
    if "t" not in m or not columns:
        fig, ax = plt.subplots(figsize=(6, 3))
        ax.axis("off")
        ax.text(0.5, 0.5, "no monitor data in monitors.csv", ha="center", va="center")
        fig.suptitle(run.title("monitors"))
        return fig
    ncol = min(3, len(columns))
    nrow = math.ceil(len(columns) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.6 * ncol, 3.0 * nrow + 0.8), squeeze=False,
                             constrained_layout=True)
    t = m["t"]
    for ax, c in zip(axes.flat, columns):
        quantity = c.rsplit(".", 1)[-1]
        scale, unit = si_scale(m[c], UNITS.get(quantity, ""))
        ax.plot(t, m[c] * scale, "-", color="C0", lw=1.2)
        ax.set_title(c, fontsize=10)
        ax.set_ylabel(f"{quantity} ({unit})" if unit else quantity)
        ax.set_xlabel("t (s)")
        ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(5))
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(columns):]:
        ax.axis("off")
    summary = fmt_errors(run.errors(), [(k, k) for k in run.errors()])
    fig.suptitle(run.title("monitor histories") + (f"\nerrors: {summary}" if summary else ""))
    return fig


# --------------------------------------------------------------------------------------------

CASES = {
    "gravity_column": plot_gravity_column,
    "wave_bar": plot_wave_bar,
    "uniaxial_compression": plot_uniaxial_compression,
}


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    case, outdir = argv[1], argv[2]
    if not os.path.isdir(outdir):
        print(f"plot_case.py: error: output folder {outdir} does not exist", file=sys.stderr)
        return 1
    mon_path = os.path.join(outdir, "monitors.csv")
    if not os.path.isfile(mon_path):
        print(f"plot_case.py: error: {mon_path} does not exist", file=sys.stderr)
        return 1
    run = Run(case, outdir, read_csv(mon_path, required=True))

    plot = CASES.get(case, plot_generic)
    try:
        fig = plot(run)
    except Exception as e:  # fail soft: a picture of the monitors beats no picture
        if plot is plot_generic:
            raise
        warn(f"the {case} figure failed ({type(e).__name__}: {e}); plotting the monitors instead")
        plt.close("all")
        fig = plot_generic(run)

    png = os.path.join(outdir, f"{case}.png")
    try:
        fig.savefig(png, dpi=120)
    except OSError as e:
        print(f"plot_case.py: error: cannot write {png} ({e})", file=sys.stderr)
        return 1
    plt.close(fig)
    print(f"plot: {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
