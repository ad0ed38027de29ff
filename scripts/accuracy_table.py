#!/usr/bin/python3
"""Collects the summary.json files under an output folder (from scripts/bench-accuracy.sh) into the
run-time-against-error table: accuracy.csv, accuracy.md and accuracy.png (log-log error vs wall).

Usage: /usr/bin/python3 scripts/accuracy_table.py out/accuracy
The error of each case is the one its reference defines best:
  gravity_column: errors.uy_rel_l2_ref (against the CHOLMOD fine-mesh solve)
  wave_bar:       errors.velocity_rel_l2 (against the 1D closed form)
"""
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

ERROR_KEY = {"gravity_column": "uy_rel_l2_ref", "wave_bar": "velocity_rel_l2"}


def main(folder):
    rows = []
    for path in sorted(glob.glob(os.path.join(folder, "*", "summary.json"))):
        with open(path) as f:
            s = json.load(f)
        key = ERROR_KEY.get(s["case"])
        if key is None or key not in s.get("errors", {}):
            continue
        rows.append({"case": s["case"], "model": s["model"], "level": s["level"],
                     "nodes_or_particles": s["particles"] or s["nodes"], "elements": s["elements"],
                     "steps": s["steps"], "wall_s": s["wall_s"], "error_key": key, "error": s["errors"][key],
                     "balance_error": s["energy"]["balance_error"]})
    if not rows:
        sys.exit(f"accuracy_table: no summary.json with a known case under {folder}")
    rows.sort(key=lambda r: (r["case"], r["model"], r["level"]))
    cols = list(rows[0].keys())
    with open(os.path.join(folder, "accuracy.csv"), "w") as f:
        f.write(",".join(cols) + "\n")
        for r in rows:
            f.write(",".join(str(r[c]) for c in cols) + "\n")
    with open(os.path.join(folder, "accuracy.md"), "w") as f:
        f.write("| case | model | level | nodes/particles | elements | steps | wall_s | error | energy balance |\n")
        f.write("| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n")
        for r in rows:
            f.write(f"| {r['case']} | {r['model']} | {r['level']} | {r['nodes_or_particles']} | {r['elements']} | "
                    f"{r['steps']} | {r['wall_s']:.3g} | {r['error']:.3g} ({r['error_key']}) | {r['balance_error']:.2g} |\n")
    fig, ax = plt.subplots(figsize=(7, 5))
    for (case, model) in sorted({(r["case"], r["model"]) for r in rows}):
        sel = [r for r in rows if r["case"] == case and r["model"] == model]
        ax.loglog([r["wall_s"] for r in sel], [r["error"] for r in sel], "o-", label=f"{case} ({model})")
        for r in sel:
            ax.annotate(f"L{r['level']}", (r["wall_s"], r["error"]), textcoords="offset points", xytext=(4, 4))
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel("relative L2 error")
    ax.set_title("Run time against error")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "accuracy.png"), dpi=120)
    print(open(os.path.join(folder, "accuracy.md")).read())


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
