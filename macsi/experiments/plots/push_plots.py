#!/usr/bin/python3
"""Figures of experiment III-A, the push-left study (Ivaldi et al. 2014, Fig. 9a, 9b and 13).

Usage: push_plots.py RESULT_JSON OUT_DIR
Writes fig9a_displacement.png, fig9b_views.png and fig13_rolling.png into OUT_DIR.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

CLASS_COLOURS = {"rolls_freely": "#d62728", "rolls_along_axis": "#ff7f0e", "does_not_roll": "#7f7f7f"}


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        res = json.load(f)
    objs = res["objects"]
    # the paper's order (Fig. 8) when the result gives it
    names = [n for n in res.get("order", []) if n in objs] or list(objs)
    labels = [objs[n].get("name", n) for n in names]
    out = sys.argv[2]
    os.makedirs(out, exist_ok=True)
    xs = range(len(names))

    # Fig. 9a: median and quartiles of the displacement per axis, and the share of view changes
    fig, axes = plt.subplots(4, 1, figsize=(9, 8), sharex=True)
    for ax, axis in zip(axes[:3], ["x", "y", "z"]):
        med = [objs[n][f"median_d{axis}"] for n in names]
        lo = [objs[n][f"median_d{axis}"] - objs[n][f"q1_d{axis}"] for n in names]
        hi = [objs[n][f"q3_d{axis}"] - objs[n][f"median_d{axis}"] for n in names]
        ax.bar(xs, med, color="#1f77b4", alpha=0.7)
        ax.errorbar(xs, med, yerr=[lo, hi], fmt="none", ecolor="k", capsize=3, lw=1)
        ax.axhline(0, color="k", lw=0.5)
        ax.set_ylabel(f"Δ{axis} (m)")
        ax.grid(alpha=0.3, axis="y")
    axes[0].set_title("Push-left: displacement in the robot frame, median and quartiles (cf. paper Fig. 9a)")
    axes[3].bar(xs, [100 * objs[n]["view_change_rate"] for n in names], color="#2ca02c", alpha=0.7)
    axes[3].set_ylabel("main view\nchanged (%)")
    axes[3].set_ylim(0, 100)
    axes[3].grid(alpha=0.3, axis="y")
    axes[3].set_xticks(list(xs))
    axes[3].set_xticklabels(labels, rotation=45, ha="right", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig9a_displacement.png"), dpi=120)
    plt.close(fig)

    # Fig. 9b: share of pushes that changed the main view and number of views per object
    fig, ax1 = plt.subplots(figsize=(9, 4))
    ax1.bar([x - 0.2 for x in xs], [100 * objs[n]["view_change_rate"] for n in names], width=0.4,
            color="#2ca02c", label="main view changed (%)")
    ax1.set_ylabel("pushes that changed the main view (%)")
    ax1.set_ylim(0, 100)
    ax2 = ax1.twinx()
    ax2.bar([x + 0.2 for x in xs], [objs[n]["n_views"] for n in names], width=0.4, color="#9467bd",
            label="views")
    ax2.set_ylabel("views learned")
    ax1.set_xticks(list(xs))
    ax1.set_xticklabels(labels, rotation=45, ha="right", fontsize=8)
    h1, l1 = ax1.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax1.legend(h1 + h2, l1 + l2, fontsize=8, loc="upper left")
    ax1.set_title("View changes and views per object (cf. paper Fig. 9b)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig9b_views.png"), dpi=120)
    plt.close(fig)

    # Fig. 13: median y displacement with the rolling thresholds
    order = sorted(names, key=lambda n: objs[n]["median_dy"], reverse=True)
    split = all("by_direction" in objs[n] for n in names)
    fig, axes = plt.subplots(2 if split else 1, 1, figsize=(9, 8 if split else 4), squeeze=False)
    ax = axes[0][0]
    ax.bar(range(len(order)), [objs[n]["median_dy"] for n in order],
           color=[CLASS_COLOURS.get(objs[n]["rolling_class"], "k") for n in order])
    # each resting side's median as a marker, named where that side rolls
    side_label = True
    for x, n in enumerate(order):
        sides = objs[n].get("by_side", {})
        if len(sides) < 2:
            continue
        for side, b in sides.items():
            if not b.get("measured"):
                continue
            cls = b.get("rolling_class", "does_not_roll")
            ax.plot(x, b["median_dy"], marker="D", ms=5, ls="none", markeredgecolor="k", markeredgewidth=0.6,
                    color="w" if cls == "does_not_roll" else CLASS_COLOURS.get(cls, "k"),
                    label="median per resting side" if side_label else None)
            side_label = False
            if cls != "does_not_roll":
                ax.annotate(side.replace("_", " "), (x, b["median_dy"]), textcoords="offset points", xytext=(6, 2),
                            fontsize=7)
    ax.axhline(0.30, color="#d62728", ls="--", lw=1, label="0.30 m: rolls freely (spherical)")
    ax.axhline(0.15, color="#ff7f0e", ls="--", lw=1, label="0.15 m: rolls along an axis (cylinder, wheels)")
    ax.set_xticks(range(len(order)))
    ax.set_xticklabels([objs[n].get("name", n) for n in order], rotation=45, ha="right", fontsize=8)
    ax.set_ylabel("median Δy after push-left (m)")
    ax.set_title("The rolling property discovered by pushing (cf. paper Fig. 13)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, axis="y")
    if split:
        # the pushes split by the long axis perception sees: end-on against the long side, on the
        # resting side the object rolls on when it does (pushes that toppled it left out)
        ax = axes[1][0]
        unlabelled = {"along": "pushed end-on", "across": "pushed on its long side", "round": "no long axis"}
        for x, n in enumerate(order):
            o = objs[n]
            side = o.get("rolls_on_side", "")
            d = o["by_side"][side]["by_direction"] if side else o["by_direction"]
            cls = o.get("rolling_class_by_direction", "does_not_roll")
            if d["along"]["pushes"] + d["across"]["pushes"] == 0:
                ax.bar(x, o["median_dy"], width=0.5, color=CLASS_COLOURS.get(cls, "k"), edgecolor="k", lw=0.5,
                       alpha=0.6, label=unlabelled.pop("round", None))
                continue
            for dx, key, hatch in ((-0.2, "along", ""), (0.2, "across", "//")):
                if d[key]["pushes"] == 0:
                    continue
                ax.bar(x + dx, d[key]["median_dy"], width=0.4, color=CLASS_COLOURS.get(cls, "k"), hatch=hatch,
                       edgecolor="k", lw=0.5,
                       label=unlabelled.pop(key, None))
            if side:
                ax.annotate(side.replace("_", " "), (x, max(d["along"]["median_dy"], d["across"]["median_dy"])),
                            textcoords="offset points", xytext=(0, 3), ha="center", fontsize=7)
        ax.axhline(0.30, color="#d62728", ls="--", lw=1)
        ax.axhline(0.15, color="#ff7f0e", ls="--", lw=1)
        ax.set_xticks(range(len(order)))
        ax.set_xticklabels([objs[n].get("name", n) for n in order], rotation=45, ha="right", fontsize=8)
        ax.set_ylabel("median Δy (m)")
        ax.set_title("By the direction of the perceived long axis (colour: the class it gives)", fontsize=10)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig13_rolling.png"), dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
