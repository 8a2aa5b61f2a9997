#!/usr/bin/env python3
"""A model of snell's distributed scheduler (src/snell/render/distributed.cpp), for job
sizes this 2-core machine cannot run.

Discrete-event simulation of the protocol as written: every render thread of every rank
asks rank 0 for a tile (ranks other than 0 by a message, one thread of a rank in MPI at a
time), rank 0 answers requests and merges results one message at a time (a single
server), each tile is rendered whole by one thread and its sums go
back to rank 0 (68 bytes a pixel without AOVs). Rank 0 is modelled rendering with all
but one of its cores (the code renders on all of them beside a main thread that polls
and serves; the model charges that thread a core, to be safe).

Tile costs come from a real render (bench/tile_costs.cpp's CSV): each measured tile's
cost per pixel-sample, at its place in the image, is the cost of the modelled frame's
tiles at the same place, times their pixels and samples. Prints a Markdown table of
parallel efficiency, T1 / (N TN): T1 = work / cores + load, one process rendering on
every core without MPI; TN = makespan + load on N ranks (each loads the scene, at once).

  bench/mpi_model.py COSTS.csv --measured-spp 16 [--width 3840 --height 2160 --spp 1024]
      [--cores 32] [--ranks 1,8,64,512] [--latency-us 5] [--bandwidth-gbps 10]
      [--serve-us 2] [--load-s 1] [--tile-split 1]
"""
import argparse
import csv
import heapq
import math

TILE = 16
BYTES_PER_PIXEL = 4 * 16 + 4  # three colour sums and the weight sum (128-bit), the count


def read_costs(path, measured_spp):
    tiles = []
    with open(path) as f:
        for row in csv.DictReader(f):
            x0, y0, x1, y1 = (int(row[k]) for k in ("x0", "y0", "x1", "y1"))
            pixels = (x1 - x0) * (y1 - y0)
            tiles.append((x0, y0, x1, y1, float(row["seconds"]) / (pixels * measured_spp)))
    width = max(t[2] for t in tiles)
    height = max(t[3] for t in tiles)
    return tiles, width, height


def frame_tiles(measured, mw, mh, width, height, spp, split):
    """Tile costs of the modelled frame, in scanline order (the order rank 0 hands
    them out); `split` > 1 cuts each tile's samples into that many work items."""
    # The measured cost per pixel-sample on a grid of the measured tiles.
    grid = {}
    for x0, y0, x1, y1, c in measured:
        grid[(x0 // TILE, y0 // TILE)] = c
    gx = (mw + TILE - 1) // TILE
    gy = (mh + TILE - 1) // TILE
    out = []
    for ty in range((height + TILE - 1) // TILE):
        for tx in range((width + TILE - 1) // TILE):
            px = min(TILE, width - tx * TILE) * min(TILE, height - ty * TILE)
            cx = min(gx - 1, int((tx * TILE + TILE / 2) / width * mw) // TILE)
            cy = min(gy - 1, int((ty * TILE + TILE / 2) / height * mh) // TILE)
            c = grid.get((cx, cy), 0.0) * px * spp
            for _ in range(split):
                out.append((c / split, px))
    return out


def simulate(tiles, ranks, cores, latency, bandwidth, serve):
    """Makespan of rendering `tiles` (cost, pixels) on `ranks` x `cores` threads."""
    events = []  # (time, seq, kind, data)
    seq = 0

    def push(t, kind, data):
        nonlocal seq
        heapq.heappush(events, (t, seq, kind, data))
        seq += 1

    next_tile = 0
    server_free = 0.0  # rank 0's main thread
    rank_mpi_free = [0.0] * ranks  # one thread of a rank in MPI at a time
    # Every thread starts by asking for a tile.
    for r in range(ranks):
        threads = cores - 1 if r == 0 else cores
        for k in range(max(1, threads)):
            push(0.0, "ask", (r, k))
    finish = 0.0
    while events:
        t, _, kind, data = heapq.heappop(events)
        if kind == "ask":
            r, k = data
            if r == 0:  # rank 0's own threads take tiles directly
                if next_tile < len(tiles):
                    cost, _ = tiles[next_tile]
                    next_tile += 1
                    push(t + cost, "ask", (r, k))
                finish = max(finish, t)
                continue
            # Request and reply through rank 0's queue, holding the rank's MPI lock.
            start = max(t, rank_mpi_free[r])
            arrive = start + latency
            served = max(arrive, server_free) + serve
            server_free = served
            back = served + latency
            rank_mpi_free[r] = back
            if next_tile < len(tiles):
                cost, px = tiles[next_tile]
                next_tile += 1
                done = back + cost
                push(done, "result", (r, k, px))
            else:
                finish = max(finish, back)
        elif kind == "result":
            r, k, px = data
            size = px * BYTES_PER_PIXEL
            start = max(t, rank_mpi_free[r])
            sent = start + size / bandwidth  # eager send: the thread goes on
            rank_mpi_free[r] = sent
            arrive = sent + latency
            served = max(arrive, server_free) + serve + size / 10e9  # the merge
            server_free = served
            finish = max(finish, served)
            push(sent, "ask", (r, k))
    return max(finish, server_free)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("costs")
    ap.add_argument("--measured-spp", type=int, required=True)
    ap.add_argument("--width", type=int, default=3840)
    ap.add_argument("--height", type=int, default=2160)
    ap.add_argument("--spp", type=int, default=1024)
    ap.add_argument("--cores", type=int, default=32)
    ap.add_argument("--ranks", default="1,8,64,512")
    ap.add_argument("--latency-us", type=float, default=5.0)
    ap.add_argument("--bandwidth-gbps", type=float, default=10.0)
    ap.add_argument("--serve-us", type=float, default=2.0)
    ap.add_argument("--load-s", type=float, default=1.0)
    ap.add_argument("--tile-split", type=int, default=1)
    a = ap.parse_args()
    measured, mw, mh = read_costs(a.costs, a.measured_spp)
    tiles = frame_tiles(measured, mw, mh, a.width, a.height, a.spp, a.tile_split)
    work = sum(c for c, _ in tiles)
    costs = sorted(c for c, _ in tiles)
    print(f"{a.width}x{a.height}, {a.spp} spp: {len(tiles)} work items, "
          f"{work:.0f} core-seconds; item cost median {costs[len(costs) // 2]:.3f} s, "
          f"max {costs[-1]:.3f} s; latency {a.latency_us} us, "
          f"{a.bandwidth_gbps} Gbit/s, rank 0 {a.serve_us} us a message, "
          f"scene load {a.load_s} s\n")
    print("| ranks x cores | threads | items per thread | makespan | efficiency |")
    print("|---:|---:|---:|---:|---:|")
    for ranks in (int(r) for r in a.ranks.split(",")):
        threads = ranks * a.cores - 1
        span = simulate(tiles, ranks, a.cores, a.latency_us * 1e-6,
                        a.bandwidth_gbps * 1e9 / 8, a.serve_us * 1e-6)
        one = work / a.cores + a.load_s  # one process, every core rendering
        eff = one / (ranks * (span + a.load_s))
        print(f"| {ranks} x {a.cores} | {threads} | {len(tiles) / threads:.1f} | "
              f"{span:.1f} s | {100 * eff:.0f}% |")


if __name__ == "__main__":
    main()
