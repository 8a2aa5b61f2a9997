#!/usr/bin/env python3
"""Writes fuzz/seeds/bsdf and fuzz/regressions/bsdf: small RGL tensor files (the measured
material's .bsdf format) with every field a BRDF file needs, and damaged variants."""
import math
import struct
from pathlib import Path


def tensor(fields):
    """The tensor file format: magic, version 1.0, then each field's header, then data."""
    head = b"tensor_file\0" + bytes([1, 0]) + struct.pack("<I", len(fields))
    size = len(head) + sum(2 + len(n) + 2 + 1 + 8 + 8 * len(sh) for n, (_, sh, _) in fields)
    out, blobs, off = head, b"", size
    for n, (dtype, shape, data) in fields:
        out += struct.pack("<H", len(n)) + n.encode() + struct.pack("<HBQ", len(shape), dtype, off)
        out += b"".join(struct.pack("<Q", s) for s in shape)
        off += len(data)
        blobs += data
    return out + blobs


def floats(v):
    return b"".join(struct.pack("<f", x) for x in v)


F32, U8 = 10, 1


def brdf(theta, phi, lam, n, tweak=None):
    nt, np_, nl = len(theta), len(phi), len(lam)
    f = {
        "description": (U8, [9], b"fuzz seed"),
        "jacobian": (U8, [1], b"\1"),
        "theta_i": (F32, [nt], floats(theta)),
        "phi_i": (F32, [np_], floats(phi)),
        "wavelengths": (F32, [nl], floats(lam)),
        "ndf": (F32, [2, n], floats([1 / math.pi] * (2 * n))),
        "sigma": (F32, [2, n], floats([0.5 + 0.5 * x / (n - 1) for _ in range(2) for x in range(n)])),
        "vndf": (F32, [np_, nt, n, n], floats([1 + (i * 7 % 5) / 10 for i in range(np_ * nt * n * n)])),
        "luminance": (F32, [np_, nt, n, n], floats([0.5 + (i * 3 % 4) / 8 for i in range(np_ * nt * n * n)])),
        "spectra": (F32, [np_, nt, nl, n, n],
                    floats([0.2 + 0.6 * (i * 5 % 7) / 7 for i in range(np_ * nt * nl * n * n)])),
    }
    if tweak:
        tweak(f)
    return tensor(list(f.items()))


def main():
    root = Path(__file__).resolve().parent
    seeds, regressions = root / "seeds" / "bsdf", root / "regressions" / "bsdf"
    seeds.mkdir(parents=True, exist_ok=True)
    regressions.mkdir(parents=True, exist_ok=True)
    iso = ([0, 0.4, 1.2], [0], [400, 550, 700], 5)
    (seeds / "isotropic.bsdf").write_bytes(brdf(*iso))
    (seeds / "anisotropic.bsdf").write_bytes(brdf([0, 0.8], [-math.pi, 0, math.pi], [360, 830], 4))
    damaged = {
        "theta_not_increasing": lambda f: f.update(theta_i=(F32, [3], floats([0, 0.4, 0.4]))),
        "huge_shape": lambda f: f.update(spectra=(F32, [1, 3, 3, 1 << 40, 1 << 40], b"")),
        "nan_table": lambda f: f.update(vndf=(F32, [1, 3, 5, 5], floats([float("nan")] * 75))),
        "zero_luminance": lambda f: f.update(luminance=(F32, [1, 3, 5, 5], floats([0] * 75))),
        "one_column": lambda f: f.update(ndf=(F32, [2, 1], floats([1, 1]))),
    }
    for name, tweak in damaged.items():
        (regressions / (name + ".bsdf")).write_bytes(brdf(*iso, tweak))


if __name__ == "__main__":
    main()
