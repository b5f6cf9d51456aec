#!/usr/bin/env python3
"""Decode a PNG (8-bit RGB/RGBA, no external libraries) and check that it shows curvefold's
window with content: at least 800x500 pixels, many distinct colours, a light paper-coloured
crease-pattern area on the right, shaded (varied) pixels in the 3D view on the left half,
and both crease-coloured (blue or red) and ruling-coloured (green or orange) pixels."""
import struct
import sys
import zlib


def read_png(path):
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, w = 8, b"", None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and ctype in (2, 6), f"unsupported PNG type {ctype}/{depth}"
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = zlib.decompress(idat)
    stride = w * bpp
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return w, h, bpp, rows


def main(path):
    w, h, bpp, rows = read_png(path)
    px = lambda x, y: tuple(rows[y][x * bpp:x * bpp + 3])
    problems = []
    if w < 800 or h < 500:
        problems.append(f"window is only {w}x{h}")
    colours = {px(x, y) for y in range(0, h, 2) for x in range(0, w, 2)}
    if len(colours) < 200:
        problems.append(f"only {len(colours)} distinct colours: the window looks empty")
    right = [px(x, y) for y in range(h // 8, h * 5 // 8, 3) for x in range(w * 5 // 8, w * 15 // 16, 3)]
    paper = sum(1 for r, g, b in right if r > 200 and g > 200 and b > 180)
    if paper < len(right) // 4:
        problems.append("no light sheet in the crease-pattern view")
    left3d = [px(x, y) for y in range(h // 8, h * 5 // 8, 3) for x in range(w // 4, w * 5 // 8, 3)]
    if len(set(left3d)) < 50:
        problems.append("the 3D view has no shading")
    crease = sum(1 for r, g, b in right if (b > 150 and r < 120) or (r > 180 and g < 90 and b < 90))
    ruling = sum(1 for r, g, b in right if (g > 120 and r < 120 and b < 120) or (r > 180 and 80 < g < 180 and b < 80))
    if crease < 20:
        problems.append("no crease-coloured pixels in the crease pattern")
    if ruling < 50:
        problems.append("no ruling-coloured pixels in the crease pattern")
    print(f"{path}: {w}x{h}, {len(colours)} colours, sheet {paper}/{len(right)}, crease {crease}, ruling {ruling} px")
    for p in problems:
        print(f"PROBLEM: {p}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
