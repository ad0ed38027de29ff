#!/usr/bin/python3
"""Case D's speed options against the full-physics run, on the monitored quantities.

    /usr/bin/python3 scripts/compare_blade_soil.py REF_OUT OUT [OUT ...]

For each OUT (a blade_soil output folder), against REF_OUT (the deformable blade at the steel's
step, no density scaling), over the common time window: the relative L2 difference of the soil's
push on the blade (fx, fy), of P1-P3's vertical displacement and of P4's bulk stress (each
against the reference's L2 norm, on the reference's sample times), and the run's wall time,
steps, dt, the added mass and the kinetic / strain energy ratio from summary.json.
"""
import json
import os
import sys

import numpy as np

from csv_columns import read_columns


def monitors(out):
    return read_columns(os.path.join(out, "monitors.csv"))


def rel_l2(t_ref, ref, t, x):
    y = np.interp(t_ref, t, x)
    n = np.linalg.norm(ref)
    return np.linalg.norm(y - ref) / n if n > 0 else float("nan")


def main():
    ref_out, outs = sys.argv[1], sys.argv[2:]
    ref = monitors(ref_out)
    cols = ["blade.fx", "blade.fy", "P1.uy", "P2.uy", "P3.uy", "P4.p"]
    print("| run | blade | density x | sub-steps | steps | dt (s) | wall (s) | " + " | ".join(cols) +
          " | added mass (kg/m) | KE/U max | KE/U mean |")
    print("|" + " --- |" * (12 + len(cols) - 3))
    for out in [ref_out] + outs:
        s = json.load(open(os.path.join(out, "summary.json")))
        m = monitors(out)
        tmax = min(ref["t"][-1], m["t"][-1])
        sel = ref["t"] <= tmax
        diffs = [rel_l2(ref["t"][sel], ref[c][sel], m["t"], m[c]) for c in cols]
        v = s["values"]
        print(f"| {os.path.basename(out.rstrip('/'))} | {s['blade_mode']} | {s['density_scale']:g} | {s['substeps']} | "
              f"{s['steps']} | {s['dt']:.3g} | {s['wall_s']:.1f} | " + " | ".join(f"{d:.3g}" for d in diffs) +
              f" | {v['added_mass_kg']:.4g} | {v['kinetic_strain_ratio_max']:.3g} | {v['kinetic_strain_ratio_mean']:.3g} |")


if __name__ == "__main__":
    main()
