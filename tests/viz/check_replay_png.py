#!/usr/bin/env python3
"""Checks screenshots of a replay page (tests/viz/replay_render.cmake): in each, the 3D view (the
left 58% of the page, below its 48 px header) must not be blank, and the robot must have moved
between the first screenshot and the others. Standard library only: PNG decoded with zlib.

  check_replay_png.py first.png later.png [...]
Exits 1, saying what it found, when a picture is blank or nothing moved."""
import struct
import sys
import zlib
from collections import Counter


def read_png(path):
    """(width, height, rows of (r, g, b) tuples) of an 8-bit RGB or RGBA, non-interlaced PNG."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise SystemExit(f"{path}: not a PNG file")
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    if depth != 8 or colour not in (2, 6) or interlace:
        raise SystemExit(f"{path}: PNG kind not handled (depth {depth}, colour type {colour}, interlace {interlace})")
    channels = 3 if colour == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * channels
    previous = bytearray(stride)
    rows = []
    for y in range(height):
        start = y * (stride + 1)
        kind, line = raw[start], bytearray(raw[start + 1:start + 1 + stride])
        if kind == 2:  # "up", the filter Chromium uses for most rows: one pass, no per-byte branches
            line = bytearray((x + b) & 255 for x, b in zip(line, previous))
        for i in range(stride if kind in (1, 3, 4) else 0):
            a = line[i - channels] if i >= channels else 0
            b = previous[i]
            c = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * channels:x * channels + 3]) for x in range(width)])
        previous = line
    return width, height, rows


def view(path):
    width, height, rows = read_png(path)
    x1, y0, y1 = int(width * 0.58) - 8, 58, height - 8
    if x1 < 50 or y1 - y0 < 50:
        raise SystemExit(f"{path}: {width}x{height} is too small for the page's layout")
    return [row[8:x1] for row in rows[y0:y1]]


def main(paths):
    if len(paths) < 2:
        raise SystemExit(__doc__)
    views = [view(p) for p in paths]
    failed = False
    for path, pixels in zip(paths, views):
        flat = [p for row in pixels for p in row]
        counts = Counter(flat)  # one pass: flat.count per colour is quadratic (80 s at 1400x900)
        background = counts.most_common(1)[0][0]
        differing = sum(1 for p in flat if max(abs(p[i] - background[i]) for i in range(3)) > 24)
        colours = len(counts)
        share = differing / len(flat)
        print(f"{path}: {colours} colours, {100 * share:.1f}% of the view differs from its background {background}")
        if colours < 64 or share < 0.01:
            print(f"{path}: the 3D view is blank (want at least 64 colours and 1% drawn)")
            failed = True
    first = views[0]
    for path, pixels in zip(paths[1:], views[1:]):
        changed = sum(1 for ra, rb in zip(first, pixels) for a, b in zip(ra, rb) if max(abs(a[i] - b[i]) for i in range(3)) > 24)
        total = len(first) * len(first[0])
        print(f"{path}: {100 * changed / total:.2f}% of the view changed since {paths[0]}")
        if changed < 0.002 * total:
            print(f"{path}: nothing moved between the two moments")
            failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
