#!/usr/bin/python3
"""Discovery churn of range-limited discovery schemes, from a run's trajectories.

Replays the agents' cell bookkeeping (agent/src/cells.cpp, state_exchange.cpp)
over every step of a `flocktrack sim --snapshot-every 1` run, in a chosen
frame, for each scheme SIDE,MARGIN,SLACK,REGION[,HYST], and prints per step:
  writer  : state-writer cell (partition) changes, flock-wide
  reader  : reader subscription changes, flock-wide
  endpoint: endpoint announcements (writer moves, readers created, removed or
            re-partitioned per region topic)
  relays  : per agent-step, announcements a topic-filtering discovery server
            relays (a writer's to every participant reading its region, a
            reader's to every participant writing in it)
  topics  : region topics an agent reads
  ratio   : states an agent hears / its true neighbours (the load budget is 2)
and checks that no true neighbour is ever outside the heard set.
HYST (a model only; the agents do not have it): a writer keeps its cell until
it is more than HYST outside it, so readers must read MARGIN >= HYST farther.

usage: cell_churn.py SNAPSHOTS.csv FRAME FIRST LAST SCHEME...
  FRAME: "sine" (the sine scenario's target, q_mt = [50 + 35 t, 295 - 35 sin t]),
  "com" (the flock's centre of mass at each step) or "absolute"; r = 9, dt = 0.002.
"""
import itertools
import sys

import numpy as np

R, DT = 9.0, 0.002


def target(t):
    return np.stack([50 + 35 * t, 295 - 35 * np.sin(t)], axis=1)


def box_gap2(q, cell, side):
    """Squared distance from q to the cell's box."""
    a = np.array(cell) * side
    g = np.maximum(0, np.maximum(a - q, q - (a + side)))
    return (g * g).sum()


def cells_within(q, radius, side):
    lo = np.floor((q - radius) / side).astype(int)
    hi = np.floor((q + radius) / side).astype(int)
    out = set()
    for cx, cy in itertools.product(range(lo[0], hi[0] + 1), range(lo[1], hi[1] + 1)):
        if box_gap2(q, (cx, cy), side) <= radius * radius:
            out.add((cx, cy))
    return out


def region_of(cell, region):
    if region == 0:  # one topic for every cell (--cells SIDE,MARGIN,SLACK,0)
        return (0, 0)
    return (cell[0] // region, cell[1] // region)


def replay(X, side, margin, slack, region, hyst=0.0):
    n = X.shape[1]
    writer = [None] * n
    covered = [None] * n
    interest = [{}] * n  # region -> frozenset of cells
    totals = dict(writer=0, reader=0, endpoint=0, relays=0, topics=0.0, heard=0, true=0)
    for k in range(X.shape[0]):
        x = X[k]
        cells = [tuple(np.floor(x[i] / side).astype(int)) for i in range(n)]
        if hyst > 0 and k > 0:
            cells = [writer[i] if box_gap2(x[i], writer[i], side) <= hyst * hyst else cells[i] for i in range(n)]
        new_interest = list(interest)
        reader_changed = [False] * n
        for i in range(n):
            need = cells_within(x[i], R + margin, side)
            if covered[i] is None or not need <= covered[i]:
                covered[i] = cells_within(x[i], R + margin + slack, side)
                by_region = {}
                for c in covered[i]:
                    by_region.setdefault(region_of(c, region), set()).add(c)
                new_interest[i] = {g: frozenset(v) for g, v in by_region.items()}
                reader_changed[i] = k > 0
        readers_on, writers_on = {}, {}
        for i in range(n):
            for g in new_interest[i]:
                readers_on[g] = readers_on.get(g, 0) + 1
            g = region_of(cells[i], region)
            writers_on[g] = writers_on.get(g, 0) + 1
        if k > 0:
            for i in range(n):
                if cells[i] != writer[i]:
                    totals["writer"] += 1
                    totals["endpoint"] += 1
                    new, old = region_of(cells[i], region), region_of(writer[i], region)
                    totals["relays"] += readers_on.get(new, 0) + (readers_on.get(old, 0) if old != new else 0)
                if reader_changed[i]:
                    totals["reader"] += 1
                    for g in set(new_interest[i]) | set(interest[i]):
                        if new_interest[i].get(g) != interest[i].get(g):
                            totals["endpoint"] += 1
                            totals["relays"] += writers_on.get(g, 0)
        totals["topics"] += sum(len(v) for v in new_interest) / n
        if k % 10 == 0:  # heard set against the true neighbours
            heard_cells = [set().union(*new_interest[i].values()) for i in range(n)]
            d = np.linalg.norm(x[:, None, :] - x[None, :, :], axis=-1)
            for i in range(n):
                for j in range(n):
                    if i == j:
                        continue
                    heard = cells[j] in heard_cells[i]
                    true = d[i, j] < R
                    if true and not heard:
                        sys.exit(f"scheme misses a neighbour: agent {i} does not hear {j} at step {k}")
                    totals["heard"] += heard
                    totals["true"] += true
        writer, interest = cells, new_interest
    steps = X.shape[0] - 1
    return (totals["writer"] / steps, totals["reader"] / steps, totals["endpoint"] / steps,
            totals["relays"] / steps / n, totals["topics"] / (steps + 1), totals["heard"] / max(1, totals["true"]))


def main():
    if len(sys.argv) < 6 or sys.argv[2] not in ("sine", "com", "absolute"):
        sys.exit(__doc__)
    snap = np.loadtxt(sys.argv[1], delimiter=",", skiprows=1)
    steps, n = int(snap[:, 0].max()) + 1, int(snap[:, 2].max()) + 1
    if snap.shape[0] != steps * n:
        sys.exit(f"{sys.argv[1]}: not every agent at every step (run flocktrack sim with --snapshot-every 1)")
    Q = snap[:, 3:5].reshape(steps, n, 2)
    first, last = int(sys.argv[3]), int(sys.argv[4])
    X = Q[first:last + 1]
    frame = sys.argv[2]
    if frame == "sine":
        X = X - target(np.arange(first, last + 1) * DT)[:, None, :]
    elif frame == "com":
        X = X - X.mean(axis=1)[:, None, :]
    print(f"steps {first}..{last}, {n} agents, cells in the frame: {frame}")
    print("scheme          writer  reader endpoint relays topics ratio")
    for scheme in sys.argv[5:]:
        v = [float(t) for t in scheme.split(",")] + [0.0]
        side, margin, slack, region, hyst = v[:5]
        if hyst > margin:
            sys.exit(f"{scheme}: HYST {hyst} > MARGIN {margin} would miss neighbours")
        w, r, e, rel, top, ratio = replay(X, side, margin, slack, int(region), hyst)
        print(f"{scheme:14s} {w:7.2f} {r:7.2f} {e:8.2f} {rel:6.2f} {top:6.2f} {ratio:5.2f}", flush=True)


if __name__ == "__main__":
    main()
