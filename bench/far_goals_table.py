#!/usr/bin/python3
"""The far-goals table from ground-truth bench logs (bench/far_goals.sh): one row per arm,
seeds side by side, the untrained control's figures beside the agent's.

Columns: visits to the goals >= 12 steps from the start (the least visited one / all of them),
goals reached by z = B(goal) along a shortest path, exact planning on the learned B, mean
policy accuracy, learned / optimal goal measure at distances 1-4, 5-12 and 13+ (pair-weighted),
goals reached through waypoints (if the log has them), and the control's shortest-path goals.
Usage: far_goals_table.py LOG..."""
import collections
import re
import sys


def parse(path):
    text = open(path).read()
    if 'goals reached' not in text:
        return None
    final = re.search(r'goals reached by their shortest path: (\d+)/(\d+) \(exact planning on the '
                      r'implied reward: (\d+)/', text)
    # Per goal: coordinates, distance, visits, rho, steps, short, planning, bleed, policy accuracy.
    goals = re.findall(r'^\((\d+),(\d+)\)\s+(\d+)\s+(\d+)\s+[\d.]+\s+-?\d+\s+(?:yes|no)\s+'
                       r'(?:yes|no)\s+[\d.]+\s+([\d.]+)', text, re.M)
    far = [int(g[3]) for g in goals if int(g[2]) >= 12]
    accuracy = sum(float(g[4]) for g in goals) / len(goals) if goals else 0.0
    bands = {'1-4': [0.0, 0.0], '5-12': [0.0, 0.0], '13+': [0.0, 0.0]}
    table = text.split('per shortest distance')[1].split('\n\n')[0] if 'per shortest distance' in text else ''
    for line in re.findall(r'^\s+(\d+)\s+(\d+)\s+([\d.]+)\s+([\d.]+)\s+([-\d.]+)', table, re.M):
        distance, pairs, optimal, learned = int(line[0]), int(line[1]), float(line[3]), float(line[4])
        band = '1-4' if distance <= 4 else '5-12' if distance <= 12 else '13+'
        bands[band][0] += pairs * learned
        bands[band][1] += pairs * optimal
    control = re.search(r'untrained control.*?: (\d+)/(\d+) goals', text)
    waypoints = re.search(r'goals reached through waypoints: (\d+)/(\d+)', text)
    control_waypoints = re.search(r'untrained control through waypoints: (\d+)/(\d+)', text)
    return dict(shortest=int(final[1]), goals=int(final[2]), planning=int(final[3]),
                accuracy=accuracy,
                far='%d/%d' % (min(far), sum(far)) if far else '-',
                ratios=[bands[b][0] / bands[b][1] if bands[b][1] else 0.0 for b in ('1-4', '5-12', '13+')],
                control=int(control[1]) if control else -1,
                waypoints=int(waypoints[1]) if waypoints else None,
                control_waypoints=int(control_waypoints[1]) if control_waypoints else None)


def main(paths):
    rows = collections.OrderedDict()
    for path in sorted(paths):
        match = re.search(r'([^/]+)_(.+)_s(\d+)\.txt$', path)
        parsed = parse(path)
        if not match or not parsed:
            continue
        rows.setdefault((match[1], match[2]), []).append((match[3], parsed))
    print('| maze | arm | seeds | far visits (min/all) | shortest | planning | policy acc | '
          'learned/optimal 1-4 / 5-12 / 13+ | waypoints | control: shortest / waypoints |')
    print('|---|---|---|---|---|---|---|---|---|---|')
    for (maze, arm), runs in rows.items():
        n = runs[0][1]['goals']
        join = lambda key: ', '.join(str(r[key]) for _, r in runs)
        ratios = ' / '.join('%.2f' % (sum(r['ratios'][k] for _, r in runs) / len(runs)) for k in range(3))
        some = lambda key: ', '.join('-' if r[key] is None else str(r[key]) for _, r in runs)
        has = lambda key: any(r[key] is not None for _, r in runs)
        waypoints = some('waypoints') if has('waypoints') else '-'
        control = join('control') + (' / ' + some('control_waypoints') if has('control_waypoints') else '')
        print(f"| {maze} | {arm} | {', '.join(s for s, _ in runs)} | {join('far')} | "
              f"{join('shortest')} /{n} | {join('planning')} | "
              f"{sum(r['accuracy'] for _, r in runs) / len(runs):.3f} | {ratios} | {waypoints} | {control} |")


if __name__ == '__main__':
    main(sys.argv[1:])
