#!/usr/bin/env python3
"""Checks a viewer screenshot of the coarse dam break: it shows particles.

usage: check_screenshot.py FILE.png WIDTH HEIGHT

The viewer draws on a background of (0.08, 0.08, 0.10), wall particles in light grey, dummies
in dark grey and fluid in a blue-to-red map (samples/viewer/particle_painter.cpp). A few steps
into a dam break the water is nearly at rest: blue. The tank (4L wide, 3L high, plus 4 l0 of
walls on each side) is fitted into the window, so the water column (L wide, 2L high, at the
left wall) covers about 1/6 of the tank's area; its pixels must be blue and lie left of the
tank's middle.
"""
import sys

import matplotlib.image

path, width, height = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
image = matplotlib.image.imread(path)[:, :, :3]  # floats in [0, 1]
if image.shape[:2] != (height, width):
    sys.exit(f"FAIL: screenshot is {image.shape[1]}x{image.shape[0]}, not {width}x{height}")
r, g, b = image[:, :, 0], image[:, :, 1], image[:, :, 2]
background = (abs(r - 0.08) < 0.03) & (abs(g - 0.08) < 0.03) & (abs(b - 0.10) < 0.03)
grey = (abs(r - g) < 0.03) & (abs(g - b) < 0.03) & (r > 0.25) & (r < 0.7)
fluid = (b > 0.6) & (b > r + 0.3) & (b > g + 0.3)
total = width * height
print(f"background {background.sum() / total:.3f}, walls {grey.sum() / total:.3f}, "
      f"fluid {fluid.sum() / total:.3f} of {total} pixels")
if background.sum() < 0.3 * total:
    sys.exit("FAIL: the background does not dominate: nothing or garbage was drawn")
if grey.sum() < 0.01 * total:
    sys.exit("FAIL: no wall particles in the screenshot")
# The column's area in pixels: the tank (4L x 3L, l0 = L/10, 4 l0 margins) fitted in the window.
L = 0.146
l0 = L / 10
tank_w, tank_h = 4 * L + 8 * l0, 3 * L + 8 * l0
scale = min(width / tank_w, height / tank_h)
column = (L * scale) * (2 * L * scale)
if not 0.5 * column <= fluid.sum() <= 1.5 * column:
    sys.exit(f"FAIL: {fluid.sum()} fluid pixels, the column covers about {column:.0f}")
columns = fluid.nonzero()[1]
if columns.mean() >= width / 2:
    sys.exit("FAIL: the water is not at the left of the tank")
print("screenshot shows the wall and the water column: pass")
