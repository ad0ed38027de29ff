#!/usr/bin/python3
"""Each PCMM model's difference from the FEM model of the same case (docs/cases.md "What every case
reports": the error against the FEM model at the same resolution).

Usage: /usr/bin/python3 scripts/compare_models.py OUT_PREFIX RUN_DIR [RUN_DIR ...]
RUN_DIRs are finished runs (any of cases A, B, C, any model); each non-FEM run is compared with the
FEM run of the same scene and level (so the PCMM cross packing of case B meets the FEM cross mesh). Writes OUT_PREFIX.csv and OUT_PREFIX.md.

The quantities, each a relative L2 difference sqrt(sum (q - q_fem)^2 / sum q_fem^2), with the FEM
curve linearly interpolated at the PCMM model's sample points:
  gravity_column        u_y and sigma_yy along x = 10 m, against height (profile.csv)
  wave_bar              v_x and sigma_xx at x = 10 m, against time (monitors.csv)
  uniaxial_compression  mean axial stress against axial strain (monitors.csv), over the strain range
                        both runs cover
"""
import csv
import json
import math
import os
import sys

import numpy as np


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def summary(d):
    with open(os.path.join(d, "summary.json")) as f:
        return json.load(f)


def rel_l2(x, q, x_ref, q_ref):
    """q(x) against q_ref interpolated at x, over the x range both cover."""
    order = np.argsort(x_ref, kind="stable")
    x_ref, q_ref = x_ref[order], q_ref[order]
    keep = (x >= x_ref[0]) & (x <= x_ref[-1])
    ref = np.interp(x[keep], x_ref, q_ref)
    den = math.sqrt(float(np.sum(ref ** 2)))
    return math.sqrt(float(np.sum((q[keep] - ref) ** 2))) / den if den > 0 else float("nan")


def stress_strain(d):
    """Axial strain and mean axial stress (compression positive) of a finished case B run."""
    m = read_csv(os.path.join(d, "monitors.csv"))
    with open(os.path.join(d, "scene_resolved.json")) as f:
        rect = json.load(f)["blocks"][0]["mesh"]["rectangle"]
    w, h = rect["size"]
    if rect.get("pattern") == "cross":
        h = rect["cells"][1] * w / rect["cells"][0] * 3 ** 0.5 / 2
    return -m["top.uy"] / h, -m["top.ry"] / w


def compare(case, d, fem):
    if case == "gravity_column":
        p, r = read_csv(os.path.join(d, "profile.csv")), read_csv(os.path.join(fem, "profile.csv"))
        return {"uy_vs_fem": rel_l2(p["y"], p["uy"], r["y"], r["uy"]),
                "syy_vs_fem": rel_l2(p["y"], p["syy"], r["y"], r["syy"])}
    if case == "wave_bar":
        m, r = read_csv(os.path.join(d, "monitors.csv")), read_csv(os.path.join(fem, "monitors.csv"))
        return {"vx_vs_fem": rel_l2(m["t"], m["x10.vx"], r["t"], r["x10.vx"]),
                "sxx_vs_fem": rel_l2(m["t"], m["x10.sxx"], r["t"], r["x10.sxx"])}
    if case == "uniaxial_compression":
        e, s = stress_strain(d)
        e_ref, s_ref = stress_strain(fem)
        return {"stress_strain_vs_fem": rel_l2(e, s, e_ref, s_ref)}
    raise SystemExit(f"compare_models: no comparison defined for case '{case}' ({d})")


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    prefix, dirs = sys.argv[1], sys.argv[2:]
    runs = [(d, summary(d)) for d in dirs]
    fem = {(s["scene"], s["level"]): d for d, s in runs if s["model"] == "fem"}
    rows = []
    for d, s in runs:
        if s["model"] == "fem":
            continue
        key = (s["scene"], s["level"])
        if key not in fem:
            sys.exit(f"compare_models: no FEM run of scene {key[0]} at level {key[1]} among the runs given")
        for q, err in compare(s["case"], d, fem[key]).items():
            rows.append({"scene": s["scene"], "model": s["model"], "level": s["level"], "particles": s["particles"],
                         "quantity": q, "rel_l2": err})
    with open(prefix + ".csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["scene", "model", "level", "particles", "quantity", "rel_l2"])
        w.writeheader()
        w.writerows(rows)
    with open(prefix + ".md", "w") as f:
        f.write("| scene | model | level | particles | quantity | difference from FEM |\n|---|---|---|---|---|---|\n")
        for r in rows:
            f.write(f"| {r['scene']} | {r['model']} | {r['level']} | {r['particles']} | {r['quantity']} | "
                    f"{100 * r['rel_l2']:.2f}% |\n")
    print(f"compare_models: wrote {prefix}.csv and {prefix}.md")


if __name__ == "__main__":
    main()
