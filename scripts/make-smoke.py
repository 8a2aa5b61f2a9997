#!/usr/bin/env python3
"""Writes scenes/assets/smoke.raw, the density grid of scenes/smoke.yaml: a plume rising
and widening from a point, with value noise (seeded, so the file is reproducible),
32 x 48 x 32 points as raw little-endian float32, x fastest, then y, then z."""
import math
import os
import struct

NX, NY, NZ = 32, 48, 32


def hash3(i, j, k):
    h = (i * 73856093) ^ (j * 19349663) ^ (k * 83492791)
    h = (h ^ (h >> 13)) * 1274126177 & 0xFFFFFFFF
    return (h & 0xFFFF) / 65535.0


def noise(x, y, z):
    i, j, k = math.floor(x), math.floor(y), math.floor(z)
    fx, fy, fz = x - i, y - j, z - k
    sx, sy, sz = (f * f * (3 - 2 * f) for f in (fx, fy, fz))
    v = 0.0
    for di in (0, 1):
        for dj in (0, 1):
            for dk in (0, 1):
                w = (sx if di else 1 - sx) * (sy if dj else 1 - sy) * (sz if dk else 1 - sz)
                v += w * hash3(i + di, j + dj, k + dk)
    return v


def main():
    out = bytearray()
    for z in range(NZ):
        for y in range(NY):
            for x in range(NX):
                u, h, w = x / (NX - 1) - 0.5, y / (NY - 1), z / (NZ - 1) - 0.5
                sway = 0.12 * math.sin(5 * h)
                radius = 0.06 + 0.3 * h
                r = math.hypot(u - sway, w) / radius
                body = max(0.0, 1 - r * r) * min(1.0, 8 * h) * (1 - 0.6 * h)
                n = 0.5 * noise(6 * u, 6 * h - 2, 6 * w) + 0.5 * noise(13 * u, 13 * h, 13 * w)
                out += struct.pack("<f", max(0.0, body * (0.4 + 1.2 * n)))
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes", "assets",
                        "smoke.raw")
    with open(path, "wb") as f:
        f.write(out)
    print(path, len(out), "bytes")


if __name__ == "__main__":
    main()
