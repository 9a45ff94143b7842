#!/usr/bin/env python3
"""Checks a viewer run that drove the paddle (--paddle --drive-paddle VX) in the coarse dam break.

usage: check_paddle.py FILE.png STDOUT.txt VX WIDTH HEIGHT

The viewer prints the simulated time and the paddle's displacement: it must be VX * t (the
paddle moves at constant velocity from rest at t = 0). In the screenshot, the paddle (wall-grey
pixels, samples/viewer/particle_painter.cpp) must stand where that displacement puts it: the
paddle is 4 l0 wide with its left face at 3/4 of the tank's width (samples/viewer/paddle.hpp),
the tank is 4L wide and 3L high with 4 l0 of wall room on each side, fitted into the window.
The rows looked at lie at 1.7L to 1.9L above the bottom: above the water of the collapsing
column at the paddle, below the control panel.
"""
import re
import sys

import matplotlib.image

path, log, vx, width, height = sys.argv[1], sys.argv[2], float(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
text = open(log).read()
time = re.search(r"steps to t = ([-0-9.e+]+) s", text)
moved = re.search(r"paddle displacement ([-0-9.e+]+) m", text)
if not time or not moved:
    sys.exit(f"FAIL: the viewer printed no time or paddle displacement:\n{text}")
t, displacement = float(time.group(1)), float(moved.group(1))
print(f"t = {t} s, paddle displacement {displacement} m, VX t = {vx * t} m")
# The printed numbers have 6 significant digits.
if abs(displacement - vx * t) > 1e-5 * max(abs(vx * t), 1e-3):
    sys.exit("FAIL: the paddle did not move at the driven velocity")

L = 0.146
l0 = L / 10
lo = round(0.75 * 4 * L / l0) * l0 + displacement
hi = lo + 4 * l0
tank_w, tank_h = 4 * L + 8 * l0, 3 * L + 8 * l0
scale = min(width / tank_w, height / tank_h)
cx, cy = 2 * L, 1.5 * L


def pixel_x(x):
    return width / 2 + (x - cx) * scale


def pixel_y(y):
    return height / 2 - (y - cy) * scale


image = matplotlib.image.imread(path)[:, :, :3]
r, g, b = image[:, :, 0], image[:, :, 1], image[:, :, 2]
grey = (abs(r - g) < 0.03) & (abs(g - b) < 0.03) & (r > 0.25) & (r < 0.7)
rows = slice(int(pixel_y(1.9 * L)), int(pixel_y(1.7 * L)))
band = slice(int(pixel_x(2 * L)), int(pixel_x(4 * L - l0)))  # right half, left of the tank wall
columns = grey[rows, band].nonzero()[1] + band.start
if columns.size == 0:
    sys.exit("FAIL: no paddle in the screenshot")
seen_lo, seen_hi = columns.min(), columns.max()
print(f"paddle pixels x {seen_lo}..{seen_hi}, expected {pixel_x(lo):.0f}..{pixel_x(hi):.0f}")
if seen_lo < pixel_x(lo - l0) or seen_hi > pixel_x(hi + l0):
    sys.exit("FAIL: wall pixels outside the place the driven paddle should be")
if seen_hi - seen_lo < 0.5 * 4 * l0 * scale:
    sys.exit("FAIL: the paddle in the screenshot is narrower than half its width")
print("screenshot shows the paddle where it was driven: pass")
