#!/usr/bin/python3
"""The plot of `mofb-reproduce discrete --harder`.

Usage: /usr/bin/python3 scripts/plot_harder.py RESULTS_HARDER_JSON [OUT_PNG]

One panel per environment: the hypervolume of the selected front as a fraction of the exact
front's (the hypervolume itself where the environment has no reference front; mean over seeds,
bars one standard deviation) against the number of candidate latents,
for the pretrained agent and the untrained-network control; solid lines the selected front,
dashed the archive. Writes OUT_PNG (default: the JSON's name with .png). Needs Debian's
python3-matplotlib.
"""
import json
import os
import sys

# plot_budget_curve.py lies next to this script (in the sources and where it is installed)
# and also selects the Agg backend.
from plot_budget_curve import draw_roles, panels


def main(path, out):
    with open(path) as f:
        doc = json.load(f)
    if doc.get("format") != "mofb-harder-benchmarks":
        raise SystemExit(f"{path}: not mofb harder-benchmark results")
    rows = doc["rows"]
    fig, axes = panels(len(rows))
    drawn = []
    for ax, row in zip(axes.flat, rows):
        points = row["points"]
        ax.set_xscale("log")
        ax.set_xlabel("candidate latents (pool, then + Gaussians)")
        ax.grid(True, which="both", alpha=0.3)
        if row["reference_hypervolume"] is None:
            # No reference front (Mountain Car): the hypervolume itself, on its own scale.
            draw_roles(ax, points, (("hypervolume", "-", "selected"),
                                    ("archive_hypervolume", "--", "archive")))
            ax.set_title(f"{row['environment']} (no reference front)", fontsize=10)
            ax.set_ylabel("HV (environment's reference point)")
        else:
            draw_roles(ax, points, (("hypervolume_ratio", "-", "selected"),
                                    ("archive_hypervolume_ratio", "--", "archive")))
            ax.set_ylim(-0.05, 1.05)
            ax.axhline(1.0, color="gray", linewidth=0.8, linestyle=":")
            ax.set_title(row["environment"], fontsize=10)
            ax.set_ylabel("HV / HV(reference front)")
        drawn.append(ax)
    for ax in list(axes.flat)[len(rows):]:
        ax.axis("off")
    if drawn:
        drawn[0].legend(fontsize=7, loc="lower right")
    fig.suptitle(f"Harder benchmarks: hypervolume against candidate budget, pretrained vs untrained\n"
                 f"control ({doc['seeds']} seeds, {doc['pretraining_steps']} pretraining steps, "
                 f"gamma {doc['gamma']})", fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)
    return fig


if __name__ == "__main__":
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    source = sys.argv[1]
    main(source, sys.argv[2] if len(sys.argv) > 2 else os.path.splitext(source)[0] + ".png")
