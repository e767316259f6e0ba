#!/usr/bin/env python3
"""pixels.py IMAGE.ppm [--min-arm N] [--min-colours N]: checks a picture of the view.

A binary PPM (P6) holds a scene, not a blank frame: at least --min-colours distinct colours
(quantized to 4 bits a channel) and no colour covering more than 90 % of it, and at least
--min-arm pixels of the arm's orange (host_sim/view/renderer.hpp kArmRgba, under any shading:
red well above blue, green between them). Prints what it found; exit 1 if a check fails.
"""
import sys


def read_ppm(path):
    with open(path, "rb") as f:
        data = f.read()
    parts = data.split(maxsplit=4)
    if parts[0] != b"P6":
        raise SystemExit(f"{path}: not a P6 PPM")
    w, h, mx = int(parts[1]), int(parts[2]), int(parts[3])
    pix = parts[4][: w * h * 3]
    if mx != 255 or len(pix) != w * h * 3:
        raise SystemExit(f"{path}: truncated or not 8-bit")
    return w, h, pix


def main():
    path = sys.argv[1]
    args = sys.argv[2:]
    min_arm = int(args[args.index("--min-arm") + 1]) if "--min-arm" in args else 500
    min_col = int(args[args.index("--min-colours") + 1]) if "--min-colours" in args else 50
    w, h, p = read_ppm(path)
    counts = {}
    arm = 0
    for i in range(0, len(p), 3):
        r, g, b = p[i], p[i + 1], p[i + 2]
        key = (r >> 4, g >> 4, b >> 4)
        counts[key] = counts.get(key, 0) + 1
        if r > 100 and b < 0.25 * r and 0.45 * r < g < 0.72 * r:
            arm += 1
    top = max(counts.values()) / (w * h)
    ok = len(counts) >= min_col and top < 0.9 and arm >= min_arm
    print(f"{path}: {w}x{h}, {len(counts)} colours, commonest {top:.0%}, arm pixels {arm}: "
          f"{'ok' if ok else 'FAIL'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
