#!/usr/bin/env python3
"""Makes the LDR-FLIP reference data that tests/diff_flip.rs checks limn against.

Writes small 8-bit sRGB PNG pairs (reference, test) and, for each pair, the per-pixel
error map and mean computed by NVIDIA's own implementation, the `flip-evaluator` PyPI
package (pip install flip-evaluator numpy). Deterministic: fixed seeds, no OS entropy.

Run from this directory: python3 make_flip_refs.py
"""
import json
import struct
import zlib

import numpy as np
import flip_evaluator as flip

W, H = 48, 40


def write_png(path, rgb8):
    h, w, _ = rgb8.shape
    raw = b"".join(b"\x00" + rgb8[y].astype(np.uint8).tobytes() for y in range(h))

    def chunk(kind, data):
        c = struct.pack(">I", len(data)) + kind + data
        return c + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def write_pfm_grey(path, values):
    h, w = values.shape
    with open(path, "wb") as f:
        f.write(b"Pf\n%d %d\n-1.0\n" % (w, h))
        f.write(values[::-1].astype("<f4").tobytes())


def write_pfm_rgb(path, rgb):
    h, w, _ = rgb.shape
    with open(path, "wb") as f:
        f.write(b"PF\n%d %d\n-1.0\n" % (w, h))
        f.write(rgb[::-1].astype("<f4").tobytes())


def to8(x):
    return np.clip(np.round(np.clip(x, 0.0, 1.0) * 255.0), 0, 255).astype(np.uint8)


yy, xx = np.mgrid[0:H, 0:W].astype(np.float64)
u, v = xx / (W - 1), yy / (H - 1)
rng = np.random.RandomState(20201)

pairs = {}
# A smooth colour ramp against itself plus Gaussian noise.
ramp = np.stack([u, v, 0.5 * (1 - u) + 0.25 * v], axis=-1)
pairs["ramp_noise"] = (ramp, ramp + rng.normal(0.0, 0.04, ramp.shape))
# Coloured checkerboard against a 3x3 box-blurred copy: edge and point features.
check = ((xx // 6 + yy // 6) % 2)[..., None] * np.array([0.9, 0.3, 0.1]) + 0.05
pad = np.pad(check, ((1, 1), (1, 1), (0, 0)), mode="edge")
blur = sum(pad[dy:dy + H, dx:dx + W] for dy in range(3) for dx in range(3)) / 9.0
pairs["checker_blur"] = (check, blur)
# Saturated stripes against a hue rotation: the chromatic channels.
stripes = np.stack([0.5 + 0.5 * np.sin(xx / 3.0), 0.5 + 0.5 * np.sin(yy / 4.0 + 1.0),
                    0.5 + 0.5 * np.cos((xx + yy) / 5.0)], axis=-1)
pairs["stripes_hue"] = (stripes, stripes[..., [1, 2, 0]] * 0.8 + 0.1 * stripes)
# Dark scene with a faint offset and a bright dot: the sRGB toe and a point feature.
dark = 0.05 + 0.05 * u[..., None] * np.ones(3)
dark_test = dark + 0.02
dark_test[20, 24] = [1.0, 1.0, 1.0]
pairs["dark_offset_dot"] = (dark, dark_test)

summary = {}
for name, (ref, test) in pairs.items():
    r8, t8 = to8(ref), to8(test)
    write_png(f"{name}_ref.png", r8)
    write_png(f"{name}_test.png", t8)
    error_map, mean, params = flip.evaluate(f"{name}_ref.png", f"{name}_test.png", "LDR",
                                            applyMagma=False)
    error_map = np.asarray(error_map, dtype=np.float32)
    if error_map.ndim == 3:
        error_map = error_map[..., 0]
    write_pfm_grey(f"{name}_flip.pfm", error_map)
    summary[name] = {"mean": float(mean), "max": float(error_map.max()), "ppd": float(params["ppd"])}
    print(name, summary[name])

# HDR pairs: linear float32 images (stored as PFM, exactly), compared with HDR-FLIP.
hdr_pairs = {}
sky = np.stack([0.5 + 3.0 * v, 0.8 + 2.0 * v, 2.0 + 1.0 * u], axis=-1)
sky[8:12, 30:34] = [60.0, 50.0, 40.0]  # a light source
hdr_pairs["hdr_sky_scaled_noisy"] = (sky, sky * 1.08 + np.abs(rng.normal(0.0, 0.05, sky.shape)))
room = 0.02 + 0.3 * ((xx // 8 + yy // 5) % 3)[..., None] * np.array([1.0, 0.8, 0.6])
room[:, :6] = 0.0  # a black strip: the median stays positive
hdr_pairs["hdr_room_fireflies"] = (room, room.copy())
hdr_pairs["hdr_room_fireflies"][1][[5, 17, 33], [40, 11, 25]] = [[25.0, 25.0, 25.0]] * 3

hdr_summary = {}
for name, (ref, test) in hdr_pairs.items():
    ref, test = ref.astype(np.float32), test.astype(np.float32)
    write_pfm_rgb(f"{name}_ref.pfm", ref)
    write_pfm_rgb(f"{name}_test.pfm", test)
    error_map, mean, params = flip.evaluate(ref, test, "HDR", applyMagma=False)
    error_map = np.asarray(error_map, dtype=np.float32)
    if error_map.ndim == 3:
        error_map = error_map[..., 0]
    write_pfm_grey(f"{name}_flip.pfm", error_map)
    hdr_summary[name] = {"mean": float(mean), "max": float(error_map.max()), "ppd": float(params["ppd"]),
                         "start_exposure": float(params["startExposure"]),
                         "stop_exposure": float(params["stopExposure"]),
                         "exposures": int(params["numExposures"])}
    print(name, hdr_summary[name])

with open("flip_reference.json", "w") as f:
    json.dump({"tool": "flip-evaluator 1.7 (pip), flip.evaluate(ref, test, 'LDR' or 'HDR')",
               "pairs": summary, "hdr_pairs": hdr_summary}, f, indent=2)
    f.write("\n")
