#!/usr/bin/env python3
"""Renders OFF meshes side by side, orthographic, flat shaded. Pure Python, for quick looks and
the docs' figures.

usage: render_mesh.py MESH.off [MESH.off ...] OUT.svg|OUT.png [--view x|y|z|iso|-x|-y|...]
                      [--size PX] [--labels "a|b|..." (SVG)] [--contours SECTIONS.json (PNG)]

OUT.svg: one polygon per front-facing triangle (painter's algorithm; large for big meshes).
OUT.png: a z-buffer raster, the meshes as panels of one image sharing one scale (zlib, no other
module needed); --contours draws the sections' contours in red on every panel where no surface
hides them (a contour on the surface shows whole, one below it is hidden)."""
import json, math, struct, sys, zlib


def read_off(path):
    tok = open(path).read().split()
    i = 1 if tok[0].upper().endswith("OFF") else 0
    stride = 6 if tok[0].upper() == "NOFF" else 3
    nv, nf = int(tok[i]), int(tok[i + 1]); i += 3
    V = []
    for _ in range(nv):
        V.append(tuple(float(t) for t in tok[i:i + 3])); i += stride
    F = []
    for _ in range(nf):
        k = int(tok[i]); F.append(tuple(int(t) for t in tok[i + 1:i + 1 + k])); i += 1 + k
    return V, F


def frame(view):
    dirs = {"x": (1, 0, 0), "y": (0, 1, 0), "z": (0, 0, 1), "iso": (1, 0.8, 0.6)}
    sign = -1 if view.startswith("-") else 1
    d = [sign * c for c in dirs[view.lstrip("-")]]
    n = math.sqrt(sum(c * c for c in d)); d = [c / n for c in d]
    up = (0, 0, 1) if abs(d[2]) < 0.9 else (0, 1, 0)
    u = [up[1] * d[2] - up[2] * d[1], up[2] * d[0] - up[0] * d[2], up[0] * d[1] - up[1] * d[0]]
    n = math.sqrt(sum(c * c for c in u)); u = [c / n for c in u]
    v = [d[1] * u[2] - d[2] * u[1], d[2] * u[0] - d[0] * u[2], d[0] * u[1] - d[1] * u[0]]
    return u, v, d


def shaded_triangles(V, F, u, v, d):
    """(projected corners, depth per corner, grey level) of every front-facing triangle."""
    light = [0.6 * d[i] + 0.4 * l for i, l in enumerate((0.3, 0.5, 0.8))]
    P = [(sum(a * b for a, b in zip(p, u)), sum(a * b for a, b in zip(p, v)), sum(a * b for a, b in zip(p, d))) for p in V]
    out = []
    for f in F:
        for j in range(1, len(f) - 1):   # fan
            t = (f[0], f[j], f[j + 1])
            a, b, c = V[t[0]], V[t[1]], V[t[2]]
            e1 = [b[i] - a[i] for i in range(3)]; e2 = [c[i] - a[i] for i in range(3)]
            nn = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]]
            L = math.sqrt(sum(x * x for x in nn)) or 1.0
            nn = [x / L for x in nn]
            if sum(x * y for x, y in zip(nn, d)) <= 0: continue   # back face
            shade = 0.25 + 0.75 * max(0.0, sum(x * y for x, y in zip(nn, light)))
            out.append(([P[i] for i in t], min(1.0, shade)))
    return P, out


def write_png(path, W, H, rgb):
    raw = b"".join(b"\x00" + bytes(rgb[y * W * 3:(y + 1) * W * 3]) for y in range(H))
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff)
    with open(path, "wb") as o:
        o.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, 2, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def main():
    args = sys.argv[1:]
    view, size, labels, contours = "iso", 500, None, []
    for opt in ("--view", "--size", "--labels", "--contours"):
        if opt in args:
            k = args.index(opt); val = args[k + 1]; del args[k:k + 2]
            if opt == "--view": view = val
            elif opt == "--size": size = int(val)
            elif opt == "--contours":   # a contour: its points, or an object holding them
                contours = [c["points"] if isinstance(c, dict) else c
                            for sec in json.load(open(val))["sections"] for c in sec.get("contours", [])]
            else: labels = val.split("|")
    *meshes, out = args
    u, v, d = frame(view)
    scenes = [shaded_triangles(*read_off(m), u, v, d) for m in meshes]
    lo = [min(p[k] for P, _ in scenes for p in P) for k in (0, 1)]
    hi = [max(p[k] for P, _ in scenes for p in P) for k in (0, 1)]
    s = (size - 20) / max(hi[0] - lo[0], hi[1] - lo[1])
    w, H = int((hi[0] - lo[0]) * s) + 20, int((hi[1] - lo[1]) * s) + 20
    px = lambda p, k: (10 + k * w + (p[0] - lo[0]) * s, H - 10 - (p[1] - lo[1]) * s)
    if out.endswith(".png"):
        W = w * len(scenes)
        rgb = bytearray(b"\xff" * (W * H * 3))
        zbuf = [-math.inf] * (W * H)
        for k, (_, tris) in enumerate(scenes):
            for corners, shade in tris:
                (x0, y0), (x1, y1), (x2, y2) = (px(p, k) for p in corners)
                z0, z1, z2 = (p[2] for p in corners)
                area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
                if area == 0: continue
                colour = (int(255 * shade * 0.55), int(255 * shade * 0.7), int(255 * shade))
                for y in range(max(0, int(min(y0, y1, y2))), min(H - 1, int(max(y0, y1, y2)) + 1) + 1):
                    for x in range(max(0, int(min(x0, x1, x2))), min(W - 1, int(max(x0, x1, x2)) + 1) + 1):
                        cx, cy = x + 0.5, y + 0.5
                        b1 = ((cx - x0) * (y2 - y0) - (x2 - x0) * (cy - y0)) / area
                        b2 = ((x1 - x0) * (cy - y0) - (cx - x0) * (y1 - y0)) / area
                        b0 = 1 - b1 - b2
                        if b0 < 0 or b1 < 0 or b2 < 0: continue
                        z = b0 * z0 + b1 * z1 + b2 * z2   # d points at the viewer: larger is nearer
                        i = y * W + x
                        if z > zbuf[i]:
                            zbuf[i] = z
                            rgb[3 * i:3 * i + 3] = bytes(colour)
        bias = 2.0 / s   # two pixels of depth: a contour on the surface is not hidden by it
        for k in range(len(scenes)):
            for c in contours:
                for a, b in zip(c, c[1:] + c[:1]):
                    pa = [sum(x * y for x, y in zip(a, e)) for e in (u, v, d)]
                    pb = [sum(x * y for x, y in zip(b, e)) for e in (u, v, d)]
                    (xa, ya), (xb, yb) = px(pa, k), px(pb, k)
                    steps = int(max(abs(xb - xa), abs(yb - ya))) + 1
                    for t in range(steps + 1):
                        f = t / steps
                        x, y, z = xa + f * (xb - xa), ya + f * (yb - ya), pa[2] + f * (pb[2] - pa[2])
                        for dx in (0, 1):
                            for dy in (0, 1):
                                X, Y = int(x) + dx, int(y) + dy
                                if 0 <= X < W and 0 <= Y < H and k * w <= X < (k + 1) * w and z + bias >= zbuf[Y * W + X]:
                                    rgb[3 * (Y * W + X):3 * (Y * W + X) + 3] = bytes((220, 30, 30))
        write_png(out, W, H, rgb)
        return
    with open(out, "w") as o:
        o.write('<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d"><rect width="100%%" height="100%%" fill="white"/>\n'
                % (w * len(scenes), H + (20 if labels else 0)))
        for k, (_, tris) in enumerate(scenes):
            polys = []
            for corners, shade in tris:
                pts = " ".join("%.1f,%.1f" % px(p, k) for p in corners)
                g = int(255 * shade)
                polys.append((sum(p[2] for p in corners) / 3, '<polygon points="%s" fill="rgb(%d,%d,%d)" stroke="rgb(%d,%d,%d)" stroke-width="0.3"/>'
                              % (pts, g * 0.55, g * 0.7, g, g * 0.55, g * 0.7, g)))
            polys.sort()
            for _, p in polys: o.write(p + "\n")
            if labels and k < len(labels):
                o.write('<text x="%d" y="%d" font-family="sans-serif" font-size="14">%s</text>\n' % (k * w + 10, H + 15, labels[k]))
        o.write("</svg>\n")


main()
