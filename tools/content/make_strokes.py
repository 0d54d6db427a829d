#!/usr/bin/env python3
"""Builds a strokes.json from a stroke recipe: every stroke is made on the mesh (actual
mesh vertices) and on the polycube (points on cube faces) by the same rule, so that the
pairs correspond in order and direction.

  make_strokes.py RECIPE.json -o OUT.strokes.json

Recipe: {"mesh": "...", "polycube": "...polycube.json", "strokes": [...]}; a stroke is
  {"name": N, "type": "loop", "axis": "y", "at": W, "region": [[lo, hi], [lo, hi]],
   "rect": [[lo, hi], [lo, hi]], "n": 8, "pc_at": W2}
      closed loop in the plane axis = W (pc_at for the polycube, default W): on the mesh
      the vertices within a thin band of the plane inside region (world ranges of the
      two other axes, in x, y, z order), on the polycube the boundary of rect (world
      ranges: the cross-section of a run of cubes); n points at equal angles around each
      one's centre.
  {"name": N, "type": "slice", "axis": "z", "at": W, "region": [[lo, hi], [lo, hi]],
   "n": 12, "pc_at": W2, "pc_region": [[lo, hi], [lo, hi]], "start": 0.0}
      closed loop in the plane axis = W like "loop", but the polycube side is the rim of
      the cells cut by the plane pc_at (within pc_region, default region), whatever their
      shape; on both sides the n points are at equal angles in coordinates normalised by
      the cross-section's extent (so a wide section matches a wide section), and the
      polycube point is where the ray from the section's centroid leaves the cells.
  {"name": N, "type": "traced", "axis": "y", "mesh": [[x, y, z], ...], "pc_at": W}
      closed loop through the given mesh points (a cross-section traced by hand, in order);
      the polycube point for each is where the ray from the centroid of the polycube's
      cross-section at pc_at (default: the points' mean height; the connected cells there
      nearest the points' centroid), in the direction of the mesh point from the points'
      centroid, leaves the cells.
  {"name": N, "type": "meridian", "loops": [L1, L2, ...], "at": F}
      open stroke through the point at turn fraction F (0..1, rounded to a point index) of
      each named slice/loop, in order: it crosses every one of them at one of their points.
  {"name": N, "type": "line", "dir": "-z", "points": [[x, y, z], ...], "radius": R}
      open stroke: for every point, the outermost surface point in direction dir on the
      line through it parallel to dir (mesh: the outermost vertex within R of that line).
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pcube  # noqa: E402


def others(a):
    return [b for b in range(3) if b != a]


def loop(verts, s):
    a = 'xyz'.index(s['axis'])
    b, c = others(a)
    at = s['at']
    reg = s['region']
    band = s.get('band', 0.004)
    pts = []
    while len(pts) < 3 * s.get('n', 8):
        pts = [v for v in verts if abs(v[a] - at) < band and reg[0][0] <= v[b] <= reg[0][1]
               and reg[1][0] <= v[c] <= reg[1][1]]
        band *= 1.5
    cb = sum(v[b] for v in pts) / len(pts)
    cc = sum(v[c] for v in pts) / len(pts)
    n = s.get('n', 8)
    start = s.get('start', 0.0)
    mesh, poly = [], []
    rect = s['rect']
    rb = (rect[0][0] + rect[0][1]) / 2
    rc = (rect[1][0] + rect[1][1]) / 2
    hb = (rect[0][1] - rect[0][0]) / 2
    hc = (rect[1][1] - rect[1][0]) / 2
    pat = s.get('pc_at', at)
    for i in range(n):
        th = start + 2 * math.pi * i / n
        best = None
        for v in pts:
            ang = math.atan2(v[c] - cc, v[b] - cb)
            d = abs((ang - th + math.pi) % (2 * math.pi) - math.pi)
            r = math.hypot(v[c] - cc, v[b] - cb)
            key = (round(d / 0.05), -r)
            if best is None or key < best[0]:
                best = (key, v)
        mesh.append([round(x, 6) for x in best[1]])
        db, dc = math.cos(th), math.sin(th)
        t = min(hb / abs(db) if abs(db) > 1e-12 else 1e30, hc / abs(dc) if abs(dc) > 1e-12 else 1e30)
        p = [0.0, 0.0, 0.0]
        p[a] = pat
        p[b] = rb + t * db
        p[c] = rc + t * dc
        poly.append([round(x, 6) for x in p])
    return mesh, poly


def ray_exit(inside, pb, pc, db, dc, cell):
    """How far along (db, dc) from (pb, pc) the ray leaves the cells `inside` says are filled:
    stepped a fiftieth of a cell at a time, then bisected."""
    t0, step = 0.0, 0.02 * cell / math.hypot(db, dc)
    while inside(pb + (t0 + step) * db, pc + (t0 + step) * dc):
        t0 += step
    t1 = t0 + step
    for _ in range(40):
        tm = (t0 + t1) / 2
        if inside(pb + tm * db, pc + tm * dc):
            t0 = tm
        else:
            t1 = tm
    return t0


def slice_loop(verts, cells, origin, cell, s):
    a = 'xyz'.index(s['axis'])
    b, c = others(a)
    at = s['at']
    reg = s['region']
    n = s.get('n', 12)
    band = s.get('band', 0.004)
    pts = []
    while len(pts) < 3 * n:
        pts = [v for v in verts if abs(v[a] - at) < band and reg[0][0] <= v[b] <= reg[0][1]
               and reg[1][0] <= v[c] <= reg[1][1]]
        band *= 1.5
    cb = sum(v[b] for v in pts) / len(pts)
    cc = sum(v[c] for v in pts) / len(pts)
    hb = max(abs(v[b] - cb) for v in pts)
    hc = max(abs(v[c] - cc) for v in pts)
    # polycube section
    pat = s.get('pc_at', at)
    k = int(math.floor((pat - origin[a]) / cell))
    preg = s.get('pc_region', reg)
    sq = set()
    for cl in cells:
        if cl[a] != k:
            continue
        xb = origin[b] + cell * (cl[b] + 0.5)
        xc = origin[c] + cell * (cl[c] + 0.5)
        if preg[0][0] <= xb <= preg[0][1] and preg[1][0] <= xc <= preg[1][1]:
            sq.add((cl[b], cl[c]))
    if not sq:
        sys.exit('stroke %s: no polycube cells in its section' % s['name'])
    pb = origin[b] + cell * (sum(q[0] for q in sq) / len(sq) + 0.5)
    pc = origin[c] + cell * (sum(q[1] for q in sq) / len(sq) + 0.5)
    phb = max(abs(origin[b] + cell * (q[0] + e) - pb) for q in sq for e in (0, 1))
    phc = max(abs(origin[c] + cell * (q[1] + e) - pc) for q in sq for e in (0, 1))

    def inside(xb, xc):
        return (int(math.floor((xb - origin[b]) / cell)), int(math.floor((xc - origin[c]) / cell))) in sq

    if not inside(pb, pc):
        sys.exit('stroke %s: the polycube section is not star-shaped around its centroid' % s['name'])
    start = s.get('start', 0.0)
    mesh, poly = [], []
    for i in range(n):
        th = start + 2 * math.pi * i / n
        best = None
        for v in pts:
            ang = math.atan2((v[c] - cc) / hc, (v[b] - cb) / hb)
            d = abs((ang - th + math.pi) % (2 * math.pi) - math.pi)
            r = math.hypot((v[c] - cc) / hc, (v[b] - cb) / hb)
            key = (round(d / 0.04), -r)
            if best is None or key < best[0]:
                best = (key, v)
        mesh.append([round(x, 6) for x in best[1]])
        db, dc = math.cos(th) * phb, math.sin(th) * phc
        t0 = ray_exit(inside, pb, pc, db, dc, cell)
        p = [0.0, 0.0, 0.0]
        p[a] = origin[a] + cell * (k + 0.5) if s.get('pc_mid', False) else pat
        p[b] = pb + t0 * db
        p[c] = pc + t0 * dc
        # snap the exit onto the lattice line it crossed
        for ax, val in ((b, p[b]), (c, p[c])):
            g = (val - origin[ax]) / cell
            if abs(g - round(g)) < 1e-6:
                p[ax] = origin[ax] + cell * round(g)
        poly.append([round(x, 6) for x in p])
    return mesh, poly


def traced_loop(cells, origin, cell, s):
    a = 'xyz'.index(s['axis'])
    b, c = others(a)
    mesh = s['mesh']
    pat = s.get('pc_at', sum(q[a] for q in mesh) / len(mesh))
    k = int(math.floor((pat - origin[a]) / cell))
    section = {(cl[b], cl[c]) for cl in cells if cl[a] == k}
    if not section:
        sys.exit('stroke %s: no polycube cells in its section' % s['name'])
    mb = sum(q[b] for q in mesh) / len(mesh)
    mc = sum(q[c] for q in mesh) / len(mesh)
    key = (int(math.floor((mb - origin[b]) / cell)), int(math.floor((mc - origin[c]) / cell)))
    seed = min(section, key=lambda q: (q[0] - key[0]) ** 2 + (q[1] - key[1]) ** 2)
    part, todo = {seed}, [seed]
    while todo:
        q = todo.pop()
        for d in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            n = (q[0] + d[0], q[1] + d[1])
            if n in section and n not in part:
                part.add(n)
                todo.append(n)
    pb = origin[b] + cell * (sum(q[0] for q in part) / len(part) + 0.5)
    pc = origin[c] + cell * (sum(q[1] for q in part) / len(part) + 0.5)

    def inside(xb, xc):
        return (int(math.floor((xb - origin[b]) / cell)), int(math.floor((xc - origin[c]) / cell))) in part

    if not inside(pb, pc):
        sys.exit('stroke %s: the polycube section is not star-shaped around its centroid' % s['name'])
    poly = []
    for q in mesh:
        db, dc = q[b] - mb, q[c] - mc
        t0 = ray_exit(inside, pb, pc, db, dc, cell)
        p = [0.0, 0.0, 0.0]
        p[a], p[b], p[c] = pat, pb + t0 * db, pc + t0 * dc
        poly.append([round(x, 6) for x in p])
    return [list(q) for q in mesh], poly


def line(verts, cells, origin, cell, s):
    sign = -1 if s['dir'][0] == '-' else 1
    a = 'xyz'.index(s['dir'][-1])
    b, c = others(a)
    r = s.get('radius', 0.01)
    mesh, poly = [], []
    for q in s['points']:
        best = None
        rr = r
        while best is None:
            for v in verts:
                if math.hypot(v[b] - q[b], v[c] - q[c]) < rr:
                    if best is None or sign * v[a] > sign * best[a]:
                        best = v
            rr *= 1.5
        mesh.append([round(x, 6) for x in best])
        ib = int(math.floor((q[b] - origin[b]) / cell))
        ic = int(math.floor((q[c] - origin[c]) / cell))
        col = []
        for cl in cells:
            if cl[b] == ib and cl[c] == ic:
                col.append(cl[a])
        if not col:
            sys.exit('stroke %s: no polycube cell under point %s' % (s['name'], q))
        k = max(col) + 1 if sign > 0 else min(col)
        p = list(q)
        p[a] = origin[a] + cell * k
        poly.append([round(x, 6) for x in p])
    return mesh, poly


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('recipe')
    ap.add_argument('-o', '--output', required=True)
    o = ap.parse_args()
    r = json.load(open(o.recipe))
    verts, tris = pcube.load_mesh(r['mesh'])
    used = sorted(set(i for t in tris for i in t))
    verts = [verts[i] for i in used]
    d, cells = pcube.load_pc(r['polycube'])
    out = []
    made = {}
    for s in r['strokes']:
        if s['type'] == 'loop':
            m, p = loop(verts, s)
        elif s['type'] == 'slice':
            m, p = slice_loop(verts, cells, d['origin'], d['cell_size'], s)
        elif s['type'] == 'traced':
            m, p = traced_loop(cells, d['origin'], d['cell_size'], s)
        elif s['type'] == 'meridian':
            m, p = [], []
            for name in s['loops']:
                lm, lp = made[name]
                j = int(round(s['at'] * len(lm))) % len(lm)
                m.append(lm[j])
                p.append(lp[j])
        else:
            m, p = line(verts, cells, d['origin'], d['cell_size'], s)
        made[s['name']] = (m, p)
        out.append((s['name'], s['type'] in ('loop', 'slice', 'traced'), m, p))
    with open(o.output, 'w') as f:
        f.write('{\n  "format": "cubist-strokes", "version": 1,\n')
        f.write('  "strokes": [\n')
        items = []
        for name, closed, m, p in out:
            items.append('    {"name": "%s", "closed": %s,\n     "mesh":     %s,\n     "polycube": %s}' % (
                name, 'true' if closed else 'false', json.dumps(m), json.dumps(p)))
        f.write(',\n'.join(items))
        f.write('\n  ]\n}\n')
    print('%d strokes written to %s' % (len(out), o.output))


if __name__ == '__main__':
    main()
