#!/usr/bin/env python3
"""Counts the pixels of given colours in a PNG: png_colours.py FILE #rrggbb ... -> JSON.

For tests that look at a screenshot (tests/cli/report_test.cpp). Reads 8-bit RGB and RGBA
PNGs, not interlaced (what Chromium writes), with the standard library only.
"""
import json
import struct
import sys
import zlib


def pixels(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise SystemExit(f"{path}: not a PNG")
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
        raise SystemExit(f"{path}: only 8-bit RGB or RGBA, not interlaced")
    channels = 3 if colour == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * channels
    previous = bytearray(stride)
    out = []
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            left = line[i - channels] if i >= channels else 0
            up = previous[i]
            corner = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + left) & 255
            elif kind == 2:
                line[i] = (line[i] + up) & 255
            elif kind == 3:
                line[i] = (line[i] + (left + up) // 2) & 255
            elif kind == 4:
                p = left + up - corner
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - corner)
                line[i] = (line[i] + (left if pa <= pb and pa <= pc else up if pb <= pc else corner)) & 255
        out.append(line)
        previous = line
    return width, height, channels, out


def main():
    width, height, channels, rows = pixels(sys.argv[1])
    wanted = {c.lower(): tuple(int(c[i:i + 2], 16) for i in (1, 3, 5)) for c in sys.argv[2:]}
    counts = {c: 0 for c in wanted}
    by_rgb = {rgb: c for c, rgb in wanted.items()}
    for row in rows:
        for x in range(width):
            rgb = tuple(row[x * channels:x * channels + 3])
            if rgb in by_rgb:
                counts[by_rgb[rgb]] += 1
    print(json.dumps({"width": width, "height": height, **counts}))


if __name__ == "__main__":
    main()
