#!/usr/bin/env python3
"""Writes the closed triangle meshes the examples and tests use (outward-facing OBJ files).

    scripts/make_meshes.py        # rewrites examples/meshes/*.obj and tests/data/{octahedron,cube_around_target2}.obj
"""
import math
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def write_obj(path, vertices, faces, comment):
    with open(path, "w") as out:
        out.write("# " + comment + "\n")
        for v in vertices:
            out.write("v %.9g %.9g %.9g\n" % v)
        for f in faces:
            out.write("f %d %d %d\n" % tuple(i + 1 for i in f))


def cylinder_x(x0, x1, y, z, radius, segments):
    """A closed cylinder along x from x0 to x1 around the line (y, z): a vessel."""
    vertices, faces = [], []
    for x in (x0, x1):
        for k in range(segments):
            a = 2 * math.pi * k / segments
            vertices.append((x, y + radius * math.cos(a), z + radius * math.sin(a)))
    vertices += [(x0, y, z), (x1, y, z)]
    c0, c1 = 2 * segments, 2 * segments + 1
    for k in range(segments):
        i, j = k, (k + 1) % segments
        faces += [(i, segments + i, segments + j), (i, segments + j, j)]  # side
        faces += [(c0, j, i), (c1, segments + i, segments + j)]  # caps
    return vertices, faces


def octahedron(cx, cy, cz, r):
    vertices = [(cx + r, cy, cz), (cx - r, cy, cz), (cx, cy + r, cz), (cx, cy - r, cz), (cx, cy, cz + r), (cx, cy, cz - r)]
    faces = [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4), (2, 0, 5), (1, 2, 5), (3, 1, 5), (0, 3, 5)]
    return vertices, faces


def cube(cx, cy, cz, h):
    """The cube of half-size h about (cx, cy, cz)."""
    vertices = [(cx + sx * h, cy + sy * h, cz + sz * h) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    faces = [t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))]
    return vertices, faces


if __name__ == "__main__":
    if len(sys.argv) > 1:
        sys.exit("usage: scripts/make_meshes.py (no arguments: it rewrites the meshes listed above)")
    v, f = cylinder_x(0.05, 0.95, 0.5, 0.7, 0.04, 32)
    v2, f2 = cylinder_x(0.05, 0.95, 0.24, 0.72, 0.04, 32)
    f += [tuple(i + len(v) for i in face) for face in f2]
    v += v2
    write_obj(os.path.join(ROOT, "examples/meshes/vessel.obj"), v, f,
              "two vessels: closed cylinders of radius 0.04 along x at (y, z) = (0.5, 0.7) and (0.24, 0.72)"
              " (scripts/make_meshes.py)")
    v, f = octahedron(0.3642, 0.5005, 0.7004, 0.06)
    write_obj(os.path.join(ROOT, "tests/data/octahedron.obj"), v, f,
              "octahedron of radius 0.06 on the Example 1 optimum's first arc (scripts/make_meshes.py)")
    v, f = cube(0.4, 0.3, 1.4, 0.05)
    write_obj(os.path.join(ROOT, "tests/data/cube_around_target2.obj"), v, f,
              "cube of half-size 0.05 about Example 1's target 2 (scripts/make_meshes.py)")
