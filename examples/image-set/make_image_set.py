#!/usr/bin/env python3
"""Writes this folder's image set: pictures a user could have taken of a
tabletop with one object on it (here drawn, 32 x 32 px: a disc or a square,
of some colour, anywhere on a grey table), one concept per kind of object.
Train concepts: red, green and yellow discs and squares, and blue squares;
the held-out concept is the blue disc (a colour and a shape seen, never
together), with 10 positives and 10 negatives (blue squares and discs of
the other colours) of its own. Deterministic: rerunning it
rewrites the same bytes.

    python3 examples/image-set/make_image_set.py [OUT_DIR]

Then, from the project's root:
    intent goal meta-train --image-set examples/image-set --image-px 32 --out blue.prior.pt ...
    intent goal learn --prior blue.prior.pt --positives-dir examples/image-set/blue-disc/positives --out blue.pt
(docs/guide.md, "Your own images").
"""
import json
import os
import random
import struct
import sys
import zlib

PX = 32
COLOURS = {"red": (200, 40, 40), "green": (40, 160, 60), "yellow": (220, 200, 40), "blue": (40, 70, 210)}
TRAIN = [(c, s) for c in ("red", "green", "yellow") for s in ("disc", "square")] + [("blue", "square")]
PER_CONCEPT = 16


def png_rgb(rows):
    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + bytes(v for pixel in row for v in pixel) for row in rows)
    header = struct.pack(">IIBBBBB", PX, PX, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


def picture(colour, shape, rng):
    """A grey table with some grain, and one object of `colour` and `shape`."""
    r = rng.uniform(4.0, 7.0)
    cx, cy = rng.uniform(r + 1, PX - r - 1), rng.uniform(r + 1, PX - r - 1)
    light = rng.uniform(0.85, 1.15)
    rows = []
    for y in range(PX):
        row = []
        for x in range(PX):
            inside = ((x - cx) ** 2 + (y - cy) ** 2 <= r * r) if shape == "disc" else \
                (abs(x - cx) <= r * 0.85 and abs(y - cy) <= r * 0.85)
            base = COLOURS[colour] if inside else (150, 150, 145)
            grain = rng.uniform(-8, 8)
            row.append(tuple(max(0, min(255, round(v * light + grain))) for v in base))
        rows.append(row)
    return png_rgb(rows)


def write(folder, pictures):
    os.makedirs(folder, exist_ok=True)
    for k, data in enumerate(pictures):
        with open(os.path.join(folder, f"{k:02d}.png"), "wb") as f:
            f.write(data)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    rng = random.Random(7)
    concepts = []
    for colour, shape in TRAIN:
        name = f"{colour}-{shape}"
        write(os.path.join(out, name, "positives"), [picture(colour, shape, rng) for _ in range(PER_CONCEPT)])
        concepts.append({"dir": name, "name": f"{colour} {shape}"})
    others = [("blue", "square")] + [(c, "disc") for c in ("red", "green", "yellow")]
    write(os.path.join(out, "blue-disc", "positives"), [picture("blue", "disc", rng) for _ in range(10)])
    write(os.path.join(out, "blue-disc", "negatives"), [picture(*others[k % 4], rng) for k in range(10)])
    concepts.append({"dir": "blue-disc", "name": "blue disc", "split": "test"})
    index = {"format": "intent.image-set", "version": 1,
             "source": {"script": "make_image_set.py", "px": PX, "seed": 7}, "concepts": concepts}
    with open(os.path.join(out, "images.json"), "w") as f:
        json.dump(index, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
