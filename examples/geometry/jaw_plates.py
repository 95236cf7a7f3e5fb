#!/usr/bin/env python3
"""Writes swing_jaw.stl (ASCII, mm): the moving plate of the laboratory jaw crusher of
examples/scenarios/jaw_crusher.json (docs/jaw_crusher.md) in its mid-stroke pose, with a vertical
hopper plate above it that keeps the feed in front of it.

Coordinates: x across the chamber (the fixed jaw is the plane x = 0 of the scenario), y along the
plates' width (side walls at y = 0 and y = 150, the plate reaches 5 mm beyond them), z up (the
bottom of the plates at z = 0). The plate runs from x = 19 mm at z = 0 (the mid-stroke setting:
closed side 15 mm, open side 23 mm for the scenario's 8 mm throw) to x = 100 mm at z = 180 mm (the
100 mm gape); the hopper plate from there up to z = 450 mm.
"""
from pathlib import Path

BOTTOM_X, TOP_X, HEIGHT, HOPPER_TOP = 19.0, 100.0, 180.0, 450.0
Y0, Y1 = -5.0, 155.0


def quad(a, b, c, d):
    """Two triangles of the quadrilateral a b c d (in order around it)."""
    return [(a, b, c), (a, c, d)]


def facets():
    plate = quad((BOTTOM_X, Y0, 0.0), (BOTTOM_X, Y1, 0.0), (TOP_X, Y1, HEIGHT), (TOP_X, Y0, HEIGHT))
    hopper = quad((TOP_X, Y0, HEIGHT), (TOP_X, Y1, HEIGHT), (TOP_X, Y1, HOPPER_TOP),
                  (TOP_X, Y0, HOPPER_TOP))
    return plate + hopper


def normal(t):
    (ax, ay, az), (bx, by, bz), (cx, cy, cz) = t
    u, v = (bx - ax, by - ay, bz - az), (cx - ax, cy - ay, cz - az)
    n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    s = sum(c * c for c in n) ** 0.5
    return tuple(c / s for c in n)


def main():
    lines = ["solid swing_jaw"]
    for t in facets():
        lines.append("  facet normal %.9g %.9g %.9g" % normal(t))
        lines.append("    outer loop")
        lines += ["      vertex %.9g %.9g %.9g" % p for p in t]
        lines += ["    endloop", "  endfacet"]
    lines.append("endsolid swing_jaw")
    (Path(__file__).parent / "swing_jaw.stl").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
