#!/usr/bin/env python3
"""Counts figure pixels in a viewer screenshot (standard library only: zlib + struct).

usage: png_figures.py SHOT.png TOP BOTTOM
Prints "left=<n> right=<n> width=<w> height=<h>": in the rows TOP..BOTTOM, the number of pixels
close to the performer's blue (#2f7fd8) in the left half and close to the character's orange
(#e07b22) or the performer-driven green (#16a34a) in the right half. Exit 2 on a decode error.
"""
import struct
import sys
import zlib


def decode(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, w = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        chunk = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", chunk)
            if depth != 8 or ctype not in (2, 6) or interlace:
                raise ValueError("unsupported PNG (depth %d, colour type %d, interlace %d)" % (depth, ctype, interlace))
        elif kind == b"IDAT":
            idat += chunk
    if w is None:
        raise ValueError("no IHDR")
    bpp = 3 if ctype == 2 else 4
    raw = zlib.decompress(idat)
    stride = w * bpp
    rows, prev, i = [], bytearray(stride), 0
    for _ in range(h):
        f = raw[i]
        i += 1
        line = bytearray(raw[i:i + stride])
        i += stride
        if f == 1:
            for x in range(bpp, stride):
                line[x] = (line[x] + line[x - bpp]) & 255
        elif f == 2:
            for x in range(stride):
                line[x] = (line[x] + prev[x]) & 255
        elif f == 3:
            for x in range(stride):
                line[x] = (line[x] + (((line[x - bpp] if x >= bpp else 0) + prev[x]) >> 1)) & 255
        elif f == 4:
            for x in range(stride):
                a = line[x - bpp] if x >= bpp else 0
                b = prev[x]
                c = prev[x - bpp] if x >= bpp else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, bpp, rows


def near(px, col, tol=60):
    return abs(px[0] - col[0]) + abs(px[1] - col[1]) + abs(px[2] - col[2]) <= tol


def main():
    path, top, bottom = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    try:
        w, h, bpp, rows = decode(path)
    except Exception as e:  # noqa: BLE001
        print("decode error: %s" % e)
        return 2
    blue, orange, green = (0x2F, 0x7F, 0xD8), (0xE0, 0x7B, 0x22), (0x16, 0xA3, 0x4A)
    left = right = 0
    for y in range(max(0, top), min(h, bottom)):
        r = rows[y]
        for x in range(w):
            px = r[x * bpp:x * bpp + 3]
            if x < w // 2:
                left += near(px, blue)
            else:
                right += near(px, orange) or near(px, green)
    print("left=%d right=%d width=%d height=%d" % (left, right, w, h))
    return 0


if __name__ == "__main__":
    sys.exit(main())
