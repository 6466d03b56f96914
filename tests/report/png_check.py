"""Checks a PNG that headless Chromium (or pdftoppm) made, with the standard library only:
its size, and how much of it is painted, and in which colors.

usage: png_check.py FILE [--size=WxH] [--min-ink=FRACTION] [--color=RRGGBB:MIN_PIXELS]...
Prints one line with what it measured; exits 1 naming the first check that fails."""
import struct
import sys
import zlib


def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise SystemExit(f"{path}: not a PNG")
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, color, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or color not in (2, 6) or interlace:
                raise SystemExit(f"{path}: expected 8-bit RGB(A), not interlaced")
            channels = 3 if color == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):  # PNG filters (RFC 2083, sec. 6)
            a = line[i - channels] if i >= channels else 0
            b = previous[i]
            c = previous[i - channels] if i >= channels else 0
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
        rows.append(bytes(line))
        previous = line
    return width, height, channels, rows


def main():
    path, args = sys.argv[1], sys.argv[2:]
    width, height, channels, rows = read_png(path)
    ink, colors = 0, {}
    wanted = [a.split("=", 1)[1] for a in args if a.startswith("--color=")]
    targets = {tuple(int(w[i:i + 2], 16) for i in (0, 2, 4)): int(w.split(":")[1]) for w in wanted}
    for row in rows:
        for x in range(0, width * channels, channels):
            rgb = (row[x], row[x + 1], row[x + 2])
            if rgb != (255, 255, 255):
                ink += 1
            if rgb in targets:
                colors[rgb] = colors.get(rgb, 0) + 1
    fraction = ink / (width * height)
    print(f"{path}: {width}x{height}, {100 * fraction:.1f} % painted"
          + "".join(f", {colors.get(t, 0)} pixels of #{''.join(f'{v:02x}' for v in t)}"
                    for t in targets))
    for a in args:
        if a.startswith("--size="):
            w, h = (int(v) for v in a[7:].split("x"))
            if (width, height) != (w, h):
                raise SystemExit(f"expected {w}x{h}, got {width}x{height}")
        if a.startswith("--min-ink=") and fraction < float(a[10:]):
            raise SystemExit(f"only {100 * fraction:.2f} % painted, expected {a[10:]}")
    for t, minimum in targets.items():
        if colors.get(t, 0) < minimum:
            raise SystemExit(f"{colors.get(t, 0)} pixels of {t}, expected at least {minimum}")


main()
