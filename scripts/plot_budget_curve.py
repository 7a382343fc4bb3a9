#!/usr/bin/python3
"""The budget-curve plot of `mofb-reproduce discrete --budget-curve`.

Usage: /usr/bin/python3 scripts/plot_budget_curve.py BUDGET_CURVE_JSON [OUT_PNG]

One panel per environment row: recovered reference points (mean over seeds, bars one standard
deviation) against the number of candidate latents, for the pretrained agent and the
untrained-network control; solid lines the selected front, dashed the archive. Writes
OUT_PNG (default: the JSON's name with .png). Needs Debian's python3-matplotlib.
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def mean_std(values):
    mean = sum(values) / len(values)
    var = sum((v - mean) ** 2 for v in values) / (len(values) - 1) if len(values) > 1 else 0.0
    return mean, math.sqrt(var)


STYLES = {"pretrained": "tab:blue", "control": "tab:red"}


def panels(count):
    """A figure with `count` panels, 2 or 3 to a line (the spares are switched off by finish)."""
    columns = 3 if count > 4 else 2
    lines = (count + columns - 1) // columns
    return plt.subplots(lines, columns, figsize=(5 * columns, 3.6 * lines), squeeze=False)


def draw_roles(ax, points, keys):
    """For each agent role, each (key, line style, label) of `keys` against the candidate count:
    the mean over seeds with bars of one standard deviation."""
    for role, color in STYLES.items():
        x = [mean_std([s["candidates"] for s in p[role]])[0] for p in points]
        for key, line, label in keys:
            stats = [mean_std([s[key] for s in p[role]]) for p in points]
            ax.errorbar(x, [m for m, _ in stats], yerr=[s for _, s in stats], fmt=line, marker="o",
                        color=color, capsize=3, markersize=4, label=f"{role}, {label}")


def main(path, out):
    with open(path) as f:
        doc = json.load(f)
    if doc.get("format") != "mofb-budget-curve":
        raise SystemExit(f"{path}: not a mofb budget curve")
    curves = doc["curves"]
    fig, axes = panels(len(curves))
    for ax, curve in zip(axes.flat, curves):
        points = curve["points"]
        size = points[0]["reference_size"]
        draw_roles(ax, points, (("recovered", "-", "selected"), ("archive_recovered", "--", "archive")))
        ax.set_xscale("log")
        ax.set_ylim(-0.3, size + 0.5)
        ax.axhline(size, color="gray", linewidth=0.8, linestyle=":")
        ax.set_title(curve["environment"], fontsize=10)
        ax.set_xlabel("candidate latents (pool, then + Gaussians)")
        ax.set_ylabel(f"reference points recovered (of {size})")
        ax.grid(True, which="both", alpha=0.3)
    for ax in list(axes.flat)[len(curves):]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=7, loc="lower right")
    fig.suptitle(f"Recovery against candidate budget: pretrained vs untrained control "
                 f"({doc['seeds']} seeds, DST {doc['dst_steps']} / FTN {doc['ftn_steps']} pretraining steps)",
                 fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    source = sys.argv[1]
    main(source, sys.argv[2] if len(sys.argv) > 2 else os.path.splitext(source)[0] + ".png")
