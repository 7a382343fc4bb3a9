#!/usr/bin/python3
"""Pretrain one reward-free FB agent on Deep Sea Treasure, extract the Pareto fronts of the
convex, concave and mirrored layouts zero-shot, and plot them against the reference fronts.

    /usr/bin/python3 examples/python/dst_pretrain_extract_plot.py [--steps 20000] [--out DIR]

Needs the mofb package (PYTHONPATH=<build>/python in a build tree) and python3-matplotlib.
"""
import argparse
import os
import time

import mofb
import mofb.plot

LAYOUTS = ("dst-convex", "dst-concave", "dst-mirrored")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20000, help="reward-free pretraining steps")
    parser.add_argument("--weights", type=int, default=121, help="preferences per layout")
    parser.add_argument("--gaussians", type=int, default=16384, help="Gaussian candidate latents")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=0, help="0 = one per CPU")
    parser.add_argument("--out", default=".", help="directory of the figure")
    args = parser.parse_args()

    # Scaled observations let one agent serve every layout (the mirrored map is wider).
    env = mofb.make("dst-convex")
    agent = mofb.Agent(env, encoding="scaled", seed=args.seed, threads=args.threads)
    start = time.perf_counter()
    agent.train(env, args.steps)
    print(f"pretrained {agent} in {time.perf_counter() - start:.1f} s")

    results = {}
    for layout in LAYOUTS:
        start = time.perf_counter()
        results[layout] = mofb.extract(
            agent, mofb.make(layout), weights=args.weights, utility="chebyshev",
            pool_episodes=512, pool_size=1000, gaussians=args.gaussians, seed=args.seed,
            threads=args.threads)
        m = results[layout].metrics["selected"]
        print(f"{layout:13s} recovered {m['recovered']:2d}/{m['reference_size']}  "
              f"hypervolume {m['hypervolume']:8.2f}  {time.perf_counter() - start:5.1f} s")

    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, "dst_fronts.png")
    mofb.plot.fronts(results, path)
    print(f"figure: {path}")


if __name__ == "__main__":
    main()
