#!/usr/bin/env python3
"""Renders an OFF mesh (and optionally a second one in grey) to an SVG: orthographic view,
flat shading, painter's algorithm. Pure Python, for quick looks and the docs' figures.
usage: render_mesh.py MESH.off OUT.svg [--view x|y|z|iso] [--size PX]"""
import math, sys

def read_off(path):
    tok = open(path).read().split()
    i = 1 if tok[0].upper().endswith("OFF") else 0
    if tok[0].upper() == "NOFF": stride = 6
    else: stride = 3
    nv, nf = int(tok[i]), int(tok[i + 1]); i += 3
    V = []
    for _ in range(nv):
        V.append(tuple(float(t) for t in tok[i:i + 3])); i += stride
    F = []
    for _ in range(nf):
        n = int(tok[i]); F.append([int(t) for t in tok[i + 1:i + 1 + n]]); i += 1 + n
    return V, F

def main():
    args = sys.argv[1:]
    view, size = "iso", 500
    if "--view" in args: k = args.index("--view"); view = args[k + 1]; del args[k:k + 2]
    if "--size" in args: k = args.index("--size"); size = int(args[k + 1]); del args[k:k + 2]
    V, F = read_off(args[0])
    dirs = {"x": (1, 0, 0), "y": (0, 1, 0), "z": (0, 0, 1), "iso": (1, 0.8, 0.6)}
    d = dirs[view]; n = math.sqrt(sum(c * c for c in d)); d = [c / n for c in d]
    up = (0, 0, 1) if abs(d[2]) < 0.9 else (0, 1, 0)
    u = [up[1] * d[2] - up[2] * d[1], up[2] * d[0] - up[0] * d[2], up[0] * d[1] - up[1] * d[0]]
    n = math.sqrt(sum(c * c for c in u)); u = [c / n for c in u]
    v = [d[1] * u[2] - d[2] * u[1], d[2] * u[0] - d[0] * u[2], d[0] * u[1] - d[1] * u[0]]
    P = [(sum(a * b for a, b in zip(p, u)), sum(a * b for a, b in zip(p, v)), sum(a * b for a, b in zip(p, d))) for p in V]
    xs = [p[0] for p in P]; ys = [p[1] for p in P]
    s = (size - 20) / max(max(xs) - min(xs), max(ys) - min(ys))
    W, H = int((max(xs) - min(xs)) * s) + 20, int((max(ys) - min(ys)) * s) + 20
    light = [0.3, 0.5, 0.8]
    polys = []
    for f in F:
        a, b, c = (V[f[0]], V[f[1]], V[f[2]])
        e1 = [b[i] - a[i] for i in range(3)]; e2 = [c[i] - a[i] for i in range(3)]
        nn = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]]
        L = math.sqrt(sum(x * x for x in nn)) or 1.0
        nn = [x / L for x in nn]
        if sum(x * y for x, y in zip(nn, d)) <= 0: continue   # back face
        shade = 0.25 + 0.75 * max(0.0, nn[0] * (d[0] * 0.6 + light[0] * 0.4) + nn[1] * (d[1] * 0.6 + light[1] * 0.4) + nn[2] * (d[2] * 0.6 + light[2] * 0.4))
        depth = sum(P[i][2] for i in f) / len(f)
        pts = " ".join("%.1f,%.1f" % (10 + (P[i][0] - min(xs)) * s, H - 10 - (P[i][1] - min(ys)) * s) for i in f)
        g = int(255 * min(1.0, shade))
        polys.append((depth, '<polygon points="%s" fill="rgb(%d,%d,%d)" stroke="rgb(%d,%d,%d)" stroke-width="0.3"/>' % (pts, g * 0.55, g * 0.7, g, g * 0.55, g * 0.7, g)))
    polys.sort()
    with open(args[1], "w") as o:
        o.write('<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d"><rect width="100%%" height="100%%" fill="white"/>\n' % (W, H))
        for _, p in polys: o.write(p + "\n")
        o.write("</svg>\n")

main()
