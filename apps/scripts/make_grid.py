#!/usr/bin/python3
"""Writes a grid of pixel centres over the image circle as CSV x_px,y_px."""
import argparse
import math
import sys

p = argparse.ArgumentParser(description=__doc__)
p.add_argument("--width", type=int, default=1024)
p.add_argument("--height", type=int, default=768)
p.add_argument("--cx", type=float, default=512)
p.add_argument("--cy", type=float, default=512)
p.add_argument("--radius", type=float, default=512)
p.add_argument("--step", type=int, default=32)
a = p.parse_args()

out = sys.stdout
out.write("x_px,y_px\n")
for j in range(a.step // 2, a.height, a.step):
    for i in range(a.step // 2, a.width, a.step):
        x, y = i + 0.5, j + 0.5
        if math.hypot(x - a.cx, y - a.cy) <= a.radius:
            out.write(f"{x},{y}\n")
