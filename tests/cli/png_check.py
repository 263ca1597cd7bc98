#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
# Checks that a PNG is a real picture, not a blank page (tests/cli/): decodes it with zlib alone
# (8-bit RGB or RGBA, non-interlaced, as Chromium writes screenshots), undoes the row filters,
# and requires at least MIN_COLOURS distinct colours and MIN_INK of the pixels away from the
# most common colour (the background). Prints the size and the counts.
# Usage: png_check.py FILE.png [MIN_COLOURS (default 64)] [MIN_INK (default 0.02)]
import struct
import sys
import zlib


def pixels(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"FAIL: {path} is not a PNG")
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
    channels = {2: 3, 6: 4}.get(colour)
    if depth != 8 or channels is None or interlace:
        sys.exit(f"FAIL: {path}: only 8-bit RGB/RGBA non-interlaced PNGs are checked")
    raw, stride = zlib.decompress(idat), width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b = previous[x]
            c = previous[x - channels] if x >= channels else 0
            if kind == 1:
                line[x] = (line[x] + a) & 255
            elif kind == 2:
                line[x] = (line[x] + b) & 255
            elif kind == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        previous = line
    return width, height, channels, rows


def main():
    path = sys.argv[1]
    min_colours = int(sys.argv[2]) if len(sys.argv) > 2 else 64
    min_ink = float(sys.argv[3]) if len(sys.argv) > 3 else 0.02
    width, height, channels, rows = pixels(path)
    counts = {}
    for row in rows:
        for x in range(0, len(row), channels):
            key = row[x:x + 3]
            counts[key] = counts.get(key, 0) + 1
    background = max(counts.values())
    ink = 1 - background / (width * height)
    print(f"{path}: {width}x{height}, {len(counts)} colours, {100 * ink:.1f}% not background")
    if len(counts) < min_colours or ink < min_ink:
        sys.exit(f"FAIL: {path} looks blank (wanted >= {min_colours} colours and "
                 f">= {100 * min_ink:.1f}% not background)")


main()
