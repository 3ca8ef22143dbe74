#!/usr/bin/env python3
"""Regenerates font.bin, the overlay's bitmap font: ASCII 32..126 rendered once from
DejaVu Sans Mono (Bitstream Vera licence, free to redistribute) with ImageMagick, 8x16 pixels
per glyph, one byte per pixel row (bit 7 = leftmost), 16 bytes per glyph, 95 glyphs.

    python3 effects/src/debug/gen_font.py   # needs ImageMagick's /usr/bin/convert
"""
import os, subprocess, tempfile

W, H = 8, 16
here = os.path.dirname(os.path.abspath(__file__))
out = bytearray()
with tempfile.TemporaryDirectory() as tmp:
    for code in range(32, 127):
        ch = chr(code)
        path = os.path.join(tmp, "g.gray")
        text = "\\\\" if ch == "\\" else ("\\%" if ch == "%" else ("\\@" if ch == "@" else ch))
        subprocess.run(["/usr/bin/convert", "-size", f"{W}x{H}", "xc:black", "-font", "DejaVu-Sans-Mono",
                        "-pointsize", "13", "-fill", "white", "-gravity", "center",
                        "-annotate", "+0+0", text, "-depth", "8", f"gray:{path}"], check=True)
        px = open(path, "rb").read()
        for y in range(H):
            row = 0
            for x in range(W):
                if px[y * W + x] >= 96:
                    row |= 0x80 >> x
            out.append(row)
open(os.path.join(here, "font.bin"), "wb").write(bytes(out))
print(f"wrote font.bin: {len(out)} bytes")
