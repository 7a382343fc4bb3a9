#!/usr/bin/python3
"""The fronts of `mofb-reproduce continuous`: per environment, every seed's front of discounted
returns (pretrained and untrained control), the hypervolume reference point, and the peers'
hypervolumes in the legend.

Usage: /usr/bin/python3 scripts/plot_continuous.py DIR   (reads DIR/continuous.json, writes
DIR/continuous-<env>.png). Needs Debian's python3-matplotlib.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# The peers' hypervolumes beside which the fronts are read (docs/RESULTS.md gives the sources).
PEERS = {
    "mo-hopper-2d-v4": "GPI-PD ≈107k, GPI-LS ≈105k, CAPQL ≈79k (200k steps, with rewards)",
    "mo-halfcheetah-v4": "GPI-LS ≈53k, GPI-PD ≈47k, CAPQL ≈39k (100-200k steps, with rewards)",
}


def plot(directory):
    with open(os.path.join(directory, "continuous.json")) as f:
        results = json.load(f)
    reference = results["protocol"]["reference"]
    for env, data in results["environments"].items():
        fig, ax = plt.subplots(figsize=(6.4, 4.8))
        for i, seed in enumerate(data["seeds"]):
            for kind, style in (("pretrained", "-o"), ("control", "--s")):
                if kind not in seed:
                    continue
                front = sorted(seed[kind]["front"])
                xs = [p[0] for p in front]
                ys = [p[1] for p in front]
                label = f"{kind}, seed {seed['seed']}: HV {seed[kind]['hypervolume'] / 1000:.1f}k"
                ax.plot(xs, ys, style, color=f"C{i if kind == 'pretrained' else i + 3}",
                        markersize=4, label=label)
        ax.plot([reference[0]], [reference[1]], "kx", label=f"reference {tuple(reference)}")
        ax.set_xlabel("objective 0 (forward velocity), discounted return")
        ax.set_ylabel("objective 1, discounted return")
        ax.set_title(f"{env}: zero-shot fronts\n{PEERS.get(env, '')}", fontsize=9)
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        out = os.path.join(directory, f"continuous-{env}.png")
        fig.tight_layout()
        fig.savefig(out, dpi=110)
        plt.close(fig)
        print("wrote", out)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    plot(sys.argv[1])
