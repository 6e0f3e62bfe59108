#!/usr/bin/env python3
"""Builds an image set (intent.image-set) of handwritten digits from the UCI
digits that Debian's python3-sklearn ships (1,797 8x8 grey images, written
by 43 people; sklearn.datasets.load_digits reads the copy in the package: no
download). One concept per digit d, "digit d": its positives are the images
of d. No generator here wrote them.

Splits: digits 0-5 train (a concept's negatives are the other train digits'
images), 6 validation (its negatives: the train digits), 7-9 test (their
negatives: every other digit's images). The issue's protocol trains on 0-6;
one of them is held out here so that choices (the step count, the iteration
kept) are made on a concept no training task showed.

    /usr/bin/python3 scripts/digits-image-set.py OUT_DIR [--per-digit N]

--per-digit N keeps the first N images of each digit (a small slice for tests).
Then: intent goal meta-train --image-set OUT_DIR --image-px 32 ...;
intent goal eval --image-set OUT_DIR ... (scripts/digits-benchmark.sh runs both
and writes data/benchmarks/digits/).
"""
import argparse
import json
import os
import struct
import zlib

from sklearn.datasets import load_digits

SPLITS = {0: "train", 1: "train", 2: "train", 3: "train", 4: "train", 5: "train", 6: "validation",
          7: "test", 8: "test", 9: "test"}


def png_grey(pixels, width, height):
    """An 8-bit greyscale PNG of `pixels` (rows of ints in 0..255)."""
    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + bytes(row) for row in pixels)
    header = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out")
    parser.add_argument("--per-digit", type=int, default=0, help="keep this many images of each digit (0: all)")
    args = parser.parse_args()
    digits = load_digits()
    kept = {d: 0 for d in range(10)}
    for index, (image, d) in enumerate(zip(digits.images, digits.target)):
        d = int(d)
        if args.per_digit and kept[d] >= args.per_digit:
            continue
        kept[d] += 1
        folder = os.path.join(args.out, f"digit-{d}", "positives")
        os.makedirs(folder, exist_ok=True)
        # 0..16 ink as dark strokes on white paper, as a scan shows them.
        pixels = [[255 - round(v * 255 / 16) for v in row] for row in image]
        with open(os.path.join(folder, f"{index:04d}.png"), "wb") as f:
            f.write(png_grey(pixels, 8, 8))
    concepts = []
    for d in range(10):
        entry = {"name": f"digit {d}", "dir": f"digit-{d}", "split": SPLITS[d]}
        # Validation sees no test image, not even as a negative.
        if SPLITS[d] == "validation":
            entry["negatives"] = [f"digit-{e}/positives" for e in range(10) if SPLITS[e] == "train"]
        if SPLITS[d] == "test":
            entry["negatives"] = [f"digit-{e}/positives" for e in range(10) if e != d]
        concepts.append(entry)
    index = {"format": "intent.image-set", "version": 1,
             "source": {"name": "UCI optical recognition of handwritten digits (scikit-learn's load_digits)",
                        "images": sum(kept.values()), "per_digit": args.per_digit},
             "concepts": concepts}
    with open(os.path.join(args.out, "images.json.tmp"), "w") as f:
        json.dump(index, f, indent=1)
    os.replace(os.path.join(args.out, "images.json.tmp"), os.path.join(args.out, "images.json"))
    print(json.dumps({"out": args.out, "images": sum(kept.values())}))


if __name__ == "__main__":
    main()
