#!/usr/bin/python3
"""Figures of experiment III-B (Ivaldi et al. 2014, Fig. 11 and 12) from macsi result files.

Usage: curiosity_plots.py RESULTS_DIR OUT_DIR
RESULTS_DIR holds one run (result.json) or a design (*/seed_*/result.json). Writes
fig11_correct_over_time.png, fig12_<strategy>_<teacher>.png (for the lowest seed of each
condition) and, for a design with its design.json, fig11_difference.png (SGIM-ACTS - random per
evaluation) into OUT_DIR.
"""
import glob
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ACTIONS = ["push", "take_lift_throw", "ask_human"]
ACTION_COLOURS = {"push": "#1f77b4", "take_lift_throw": "#ff7f0e", "ask_human": "#2ca02c"}
CONDITION_STYLE = {
    ("sgim", "unbiased"): ("#d62728", "-"),
    ("sgim", "biased"): ("#d62728", "--"),
    ("random", "unbiased"): ("#1f77b4", "-"),
    ("random", "biased"): ("#1f77b4", "--"),
}


def load_runs(root):
    paths = sorted(glob.glob(os.path.join(root, "**", "result.json"), recursive=True))
    runs = []
    for p in paths:
        with open(p) as f:
            r = json.load(f)
        if "evaluations" in r and "summary" in r:
            runs.append(r)
    return runs


def t_quantile_975(n):
    table = {1: 12.71, 2: 4.30, 3: 3.18, 4: 2.78, 5: 2.57, 6: 2.45, 7: 2.36, 8: 2.31, 9: 2.26, 10: 2.23,
             11: 2.20, 12: 2.18, 13: 2.16, 14: 2.14, 15: 2.13, 19: 2.09, 24: 2.06, 29: 2.05}
    if n in table:
        return table[n]
    return 1.96 if n > 29 else table[max(k for k in table if k <= n)]


def mean_ci(values):
    n = len(values)
    m = sum(values) / n
    if n < 2:
        return m, 0.0
    sd = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1))
    return m, t_quantile_975(n - 1) * sd / math.sqrt(n)


def fig11(runs, out):
    groups = {}
    for r in runs:
        s = r["summary"]
        groups.setdefault((s["strategy"], s["teacher"]), []).append(r)
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for key in sorted(groups):
        rs = groups[key]
        steps = sorted({e["step"] for r in rs for e in r["evaluations"]})
        xs, ms, cis = [], [], []
        for st in steps:
            vals = [e["correct"] for r in rs for e in r["evaluations"] if e["step"] == st]
            if len(vals) == len(rs):
                m, ci = mean_ci(vals)
                xs.append(st)
                ms.append(m)
                cis.append(ci)
        colour, style = CONDITION_STYLE.get(key, ("k", "-"))
        label = f"{'SGIM-ACTS' if key[0] == 'sgim' else 'random'}, {key[1]} teacher (n={len(rs)})"
        ax.plot(xs, ms, style, color=colour, label=label)
        ax.fill_between(xs, [m - c for m, c in zip(ms, cis)], [m + c for m, c in zip(ms, cis)], color=colour,
                        alpha=0.12)
    total = runs[0]["evaluations"][0]["total"] if runs and runs[0]["evaluations"] else 64
    ax.axhline(57, color="#d62728", lw=0.6, ls=":", label="paper: SGIM-ACTS final (57/64)")
    ax.axhline(50, color="#1f77b4", lw=0.6, ls=":", label="paper: random final (50/64)")
    ax.set_xlabel("decision step")
    ax.set_ylabel(f"evaluation images recognised (of {total})")
    ax.set_ylim(0, total)
    ax.set_title("Recognition of the evaluation database over time (cf. paper Fig. 11)")
    ax.legend(fontsize=7, loc="lower right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig11_correct_over_time.png"), dpi=120)
    plt.close(fig)


def fig12(run, out):
    s = run["summary"]
    objects = run["config"]["objects"]
    cmap = plt.get_cmap("tab10")
    obj_colour = {o: cmap(i % 10) for i, o in enumerate(objects)}
    fig = plt.figure(figsize=(8, 5))
    gs = fig.add_gridspec(3, 1, height_ratios=[5, 0.5, 0.5], hspace=0.15)
    ax = fig.add_subplot(gs[0])
    steps = [e["step"] for e in run["evaluations"]]
    for o in objects:
        ax.plot(steps, [e["f_measure"].get(o, 0.0) for e in run["evaluations"]], color=obj_colour[o], label=o)
    ax.set_ylabel("f-measure")
    ax.set_ylim(0, 1.02)
    ax.set_xlim(0, max(1, len(run["steps"])))
    ax.legend(fontsize=7, ncol=5, loc="lower right")
    ax.set_title(f"{'SGIM-ACTS' if s['strategy'] == 'sgim' else 'random'}, {s['teacher']} teacher, seed {s['seed']}"
                 " (cf. paper Fig. 12)")
    ax.grid(alpha=0.3)
    ax.tick_params(labelbottom=False)
    for row, (key, colours, name) in enumerate(
            [("object", obj_colour, "object"), ("strategy", ACTION_COLOURS, "action")]):
        a = fig.add_subplot(gs[1 + row], sharex=ax)
        for st in run["steps"]:
            a.barh(0, 1, left=st["step"] - 1, color=colours.get(st[key], "grey"), edgecolor="none")
        a.set_yticks([0])
        a.set_yticklabels([name], fontsize=8)
        a.set_ylim(-0.5, 0.5)
        if row == 0:
            a.tick_params(labelbottom=False)
    a.set_xlabel("decision step")
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in ACTION_COLOURS.values()]
    fig.legend(handles, list(ACTION_COLOURS), fontsize=7, loc="lower left", ncol=3)
    fig.savefig(os.path.join(out, f"fig12_{s['strategy']}_{s['teacher']}.png"), dpi=120, bbox_inches="tight")
    plt.close(fig)


def fig11_difference(design, out):
    """SGIM-ACTS - random per evaluation, seed-paired, from design.json's paired_over_time."""
    series = design.get("paired_over_time") or {}
    if not series:
        return
    fig, ax = plt.subplots(figsize=(7, 3.6))
    for key, style, colour in (("sgim_minus_random_unbiased", "-", "#d62728"),
                               ("sgim_minus_random_biased", "--", "#ff7f0e")):
        rows = series.get(key)
        if not rows:
            continue
        xs = [r["step"] for r in rows]
        ms = [r["mean"] for r in rows]
        ax.plot(xs, ms, style, color=colour, label=f"{key.rsplit('_', 1)[1]} teacher (n={rows[-1]['n']})")
        ax.fill_between(xs, [r["low"] for r in rows], [r["high"] for r in rows], color=colour, alpha=0.12)
    ax.axhline(0, color="k", lw=0.8)
    ax.axhline(7, color="#7f7f7f", lw=0.6, ls=":", label="paper: final 57 - 50")
    ax.set_xlabel("decision step")
    ax.set_ylabel("SGIM-ACTS - random (images)")
    ax.set_title("SGIM-ACTS minus random choice, seed-paired, mean and 95 % interval")
    ax.legend(fontsize=7, loc="upper right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig11_difference.png"), dpi=120)
    plt.close(fig)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    runs = load_runs(sys.argv[1])
    if not runs:
        sys.exit(f"curiosity_plots: no result.json with evaluations under {sys.argv[1]}")
    os.makedirs(sys.argv[2], exist_ok=True)
    fig11(runs, sys.argv[2])
    design_file = os.path.join(sys.argv[1], "design.json")
    if os.path.exists(design_file):
        with open(design_file) as f:
            fig11_difference(json.load(f), sys.argv[2])
    firsts = {}
    for r in runs:
        s = r["summary"]
        key = (s["strategy"], s["teacher"])
        if key not in firsts or s["seed"] < firsts[key]["summary"]["seed"]:
            firsts[key] = r
    for r in firsts.values():
        fig12(r, sys.argv[2])


if __name__ == "__main__":
    main()
