#!/usr/bin/env python3
"""Compare two renders of the same scene pixel by pixel (numpy + PIL).

    python compare_images.py A.png B.png [--background R,G,B] [--tolerance 1] [--diff d.png]

Coverage = pixels that differ from the background colour (by default the colour of the
top-left pixel of A; --background takes 0-1 floats as in the scene file, rounded as
tileshade writes them, floor(255 c + 0.5)). Prints each image's coverage, the pixels
covered in one image only, and the pixels whose largest channel difference exceeds the
tolerance (default 1 level), with a histogram of the differences. Exit status 0 always
(it reports; it does not judge). --diff writes |A - B| * 32 as a PNG.
"""
import argparse
import sys

import numpy as np
from PIL import Image


def load(p):
    return np.asarray(Image.open(p).convert("RGB"), dtype=np.int16)


def main():
    ap = argparse.ArgumentParser(description="pixel-by-pixel comparison of two PNGs")
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--background", help="R,G,B in 0..1 (default: A's top-left pixel)")
    ap.add_argument("--tolerance", type=int, default=1, help="levels allowed (default 1)")
    ap.add_argument("--diff", help="write an amplified difference image here")
    args = ap.parse_args()
    a, b = load(args.a), load(args.b)
    if a.shape != b.shape:
        sys.exit(f"sizes differ: {a.shape[1]}x{a.shape[0]} vs {b.shape[1]}x{b.shape[0]}")
    if args.background:
        bg = np.floor(255 * np.array([float(x) for x in args.background.split(",")]) + 0.5)
    else:
        bg = a[0, 0]
    bg = bg.astype(np.int16)
    cov_a = (a != bg).any(axis=2)
    cov_b = (b != bg).any(axis=2)
    d = np.abs(a - b).max(axis=2)
    n = d.size
    print(f"size {a.shape[1]}x{a.shape[0]}, background {tuple(int(x) for x in bg)}")
    print(f"coverage A {cov_a.sum()}  B {cov_b.sum()}  both {(cov_a & cov_b).sum()}  "
          f"A only {(cov_a & ~cov_b).sum()}  B only {(~cov_a & cov_b).sum()}")
    print(f"pixels differing by > {args.tolerance} level(s): {(d > args.tolerance).sum()} "
          f"(inside both coverages {((d > args.tolerance) & cov_a & cov_b).sum()}), "
          f"identical {(d == 0).sum()} of {n}, max difference {d.max()}")
    hist = np.bincount(d.ravel(), minlength=3)
    shown = ", ".join(f"{k}: {v}" for k, v in enumerate(hist) if v and k <= 8)
    print(f"histogram of max channel difference: {shown}"
          + (f", >8: {hist[9:].sum()}" if hist.size > 9 and hist[9:].sum() else ""))
    if args.diff:
        Image.fromarray(np.clip(np.abs(a - b) * 32, 0, 255).astype(np.uint8)).save(args.diff)


if __name__ == "__main__":
    main()
