#!/usr/bin/python3
"""Front-versus-reference plots of `mofb-reproduce discrete` results (or `mofb extract --json
FILE`).

Usage: /usr/bin/python3 scripts/plot_fronts.py DIR_OR_JSON...

Every extraction JSON found (recursively) gets a PNG beside it: the reference Pareto front, the
selected front and the archive front, for two-objective results; for more objectives, one panel
per consecutive pair of objectives. Needs Debian's python3-matplotlib.
"""
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def extraction_files(paths):
    for path in paths:
        if os.path.isdir(path):
            yield from sorted(glob.glob(os.path.join(path, "**", "*.json"), recursive=True))
        else:
            yield path


def plot(path):
    with open(path) as f:
        doc = json.load(f)
    if doc.get("format") != "mofb-extraction-results":
        return None
    fronts = doc["fronts"]
    objectives = doc["objectives"]
    names = doc.get("objective_names", [])
    label = [names[i] if i < len(names) else f"objective {i}" for i in objectives]
    dim = len(objectives)
    pairs = [(0, 1)] if dim == 2 else [(k, k + 1) for k in range(0, dim - 1, 2)] if dim > 2 else []
    if not pairs:
        return None
    fig, axes = plt.subplots(1, len(pairs), figsize=(5 * len(pairs), 4.2), squeeze=False)
    metrics = doc["metrics"]["selected"]
    for ax, (a, b) in zip(axes[0], pairs):
        for key, style in (("reference", dict(marker="o", s=90, facecolors="none", edgecolors="black", label="reference")),
                           ("archive", dict(marker="x", s=40, color="tab:orange", label="archive")),
                           ("selected", dict(marker=".", s=60, color="tab:blue", label="selected"))):
            points = fronts.get(key, [])
            if points:
                ax.scatter([p[a] for p in points], [p[b] for p in points], **style)
        ax.set_xlabel(label[a])
        ax.set_ylabel(label[b])
        ax.grid(alpha=0.3)
    axes[0][0].legend(loc="best", fontsize=8)
    fig.suptitle(f"{doc['environment']}: {len(doc['weights'])} weights, selected front recovers "
                 f"{metrics['recovered']}/{metrics['reference_size']}", fontsize=10)
    fig.tight_layout()
    out = os.path.splitext(path)[0] + ".png"
    fig.savefig(out, dpi=90)
    plt.close(fig)
    return out


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    written = [p for p in (plot(f) for f in extraction_files(argv[1:])) if p]
    for p in written:
        print(p)
    print(f"{len(written)} plots", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
