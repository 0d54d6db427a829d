#!/usr/bin/env python3
"""Helpers for making Cubist content (pure Python, stdlib only).

  pcube.py info MESH
      vertex/triangle counts and bounding box.
  pcube.py voxelize MESH --cell S [--origin X Y Z] [--sub N] [--thresh T] -o OUT.json
      candidate polycube: a cell is filled when at least T of its N^3 sub-samples lie
      inside the mesh (ray parity, majority vote over the x, y and z rays, so that a few
      holes do not spoil it).
  pcube.py occupancy MESH POLYCUBE [--sub N]
      per-cell inside fraction as slices (digits 0-9), filled cells marked.
  pcube.py slices POLYCUBE [--axis y]
      ASCII slices of the cells ('#' filled).
  pcube.py check POLYCUBE
      edge- and corner-only contacts, components, squares, Euler characteristic, genus.
  pcube.py repair POLYCUBE -o OUT.json
      adds cells until no edge- or corner-only contact is left (greedy).
"""
import argparse
import json
import math
import sys


# ---------------------------------------------------------------- mesh

def load_mesh(path):
    verts, tris = [], []
    if path.endswith('.obj'):
        with open(path) as f:
            for line in f:
                if line.startswith('v '):
                    p = line.split()
                    verts.append((float(p[1]), float(p[2]), float(p[3])))
                elif line.startswith('f '):
                    idx = []
                    for tok in line.split()[1:]:
                        i = int(tok.split('/')[0])
                        idx.append(i - 1 if i > 0 else len(verts) + i)
                    for k in range(1, len(idx) - 1):
                        tris.append((idx[0], idx[k], idx[k + 1]))
    elif path.endswith('.off'):
        with open(path) as f:
            toks = []
            for line in f:
                line = line.split('#')[0]
                toks.extend(line.split())
        assert toks[0] == 'OFF'
        nv, nf = int(toks[1]), int(toks[2])
        pos = 4
        for _ in range(nv):
            verts.append((float(toks[pos]), float(toks[pos + 1]), float(toks[pos + 2])))
            pos += 3
        for _ in range(nf):
            n = int(toks[pos])
            idx = [int(t) for t in toks[pos + 1:pos + 1 + n]]
            pos += 1 + n
            for k in range(1, n - 1):
                tris.append((idx[0], idx[k], idx[k + 1]))
    else:
        sys.exit('unsupported mesh format: ' + path)
    return verts, tris


def bbox(verts, tris=None):
    used = verts
    if tris is not None:
        ids = set(i for t in tris for i in t)
        used = [verts[i] for i in ids]
    lo = [min(v[a] for v in used) for a in range(3)]
    hi = [max(v[a] for v in used) for a in range(3)]
    return lo, hi


def inside_grid(verts, tris, origin, step, dims):
    """inside[(i,j,k)] for the sample points origin + step*(i+0.5, ...), majority of
    the parity along x, y and z."""
    votes = {}
    jitter = (1.234567e-7, 2.345678e-7, 3.456789e-7)
    for a in range(3):
        b, c = (a + 1) % 3, (a + 2) % 3
        cols = {}
        ob, oc = origin[b] + jitter[b], origin[c] + jitter[c]
        for t in tris:
            p0, p1, p2 = verts[t[0]], verts[t[1]], verts[t[2]]
            bs = (p0[b], p1[b], p2[b])
            cs = (p0[c], p1[c], p2[c])
            jb0 = max(0, int(math.ceil((min(bs) - ob) / step - 0.5)))
            jb1 = min(dims[b] - 1, int(math.floor((max(bs) - ob) / step - 0.5)))
            if jb1 < jb0:
                continue
            jc0 = max(0, int(math.ceil((min(cs) - oc) / step - 0.5)))
            jc1 = min(dims[c] - 1, int(math.floor((max(cs) - oc) / step - 0.5)))
            if jc1 < jc0:
                continue
            d = (bs[1] - bs[0]) * (cs[2] - cs[0]) - (bs[2] - bs[0]) * (cs[1] - cs[0])
            if d == 0:
                continue
            for jb in range(jb0, jb1 + 1):
                qb = ob + step * (jb + 0.5)
                for jc in range(jc0, jc1 + 1):
                    qc = oc + step * (jc + 0.5)
                    l1 = ((qb - bs[0]) * (cs[2] - cs[0]) - (bs[2] - bs[0]) * (qc - cs[0])) / d
                    l2 = ((bs[1] - bs[0]) * (qc - cs[0]) - (qb - bs[0]) * (cs[1] - cs[0])) / d
                    l0 = 1 - l1 - l2
                    if l0 < 0 or l1 < 0 or l2 < 0:
                        continue
                    x = l0 * p0[a] + l1 * p1[a] + l2 * p2[a]
                    cols.setdefault((jb, jc), []).append(x)
        for (jb, jc), xs in cols.items():
            xs.sort()
            for ia in range(dims[a]):
                q = origin[a] + step * (ia + 0.5)
                n = 0
                for x in xs:
                    if x < q:
                        n += 1
                    else:
                        break
                if n % 2 == 1:
                    key = [0, 0, 0]
                    key[a], key[b], key[c] = ia, jb, jc
                    key = tuple(key)
                    votes[key] = votes.get(key, 0) + 1
    return set(k for k, v in votes.items() if v >= 2)


def occupancy(verts, tris, origin, cell, dims, sub):
    step = cell / sub
    inside = inside_grid(verts, tris, origin, step, [d * sub for d in dims])
    occ = {}
    for (i, j, k) in inside:
        key = (i // sub, j // sub, k // sub)
        occ[key] = occ.get(key, 0) + 1
    n = float(sub ** 3)
    return {k: v / n for k, v in occ.items()}


# ---------------------------------------------------------------- polycube

def load_pc(path):
    with open(path) as f:
        d = json.load(f)
    return d, set(tuple(c) for c in d['cells'])


def save_pc(path, cell, origin, cells, extra=None):
    cells = sorted(cells)
    lines = []
    row = []
    for c in cells:
        row.append('[%d, %d, %d]' % c)
        if len(row) == 8:
            lines.append(', '.join(row))
            row = []
    if row:
        lines.append(', '.join(row))
    with open(path, 'w') as f:
        f.write('{"format": "cubist-polycube", "version": 1,\n')
        f.write(' "cell_size": %s, "origin": [%s],\n' % (repr(cell), ', '.join(repr(round(o, 6)) for o in origin)))
        if extra:
            for k, v in extra.items():
                f.write(' "%s": %s,\n' % (k, json.dumps(v)))
        f.write(' "cells": [\n  ' + ',\n  '.join(lines) + ']}\n')


def problems(cells):
    """(edge-only contacts, corner-only contacts) as lists of cell pairs."""
    edges, corners = [], []
    for c in cells:
        x, y, z = c
        # edge diagonals: pairs differing in two coords by 1
        for (dx, dy, dz) in ((1, 1, 0), (1, -1, 0), (1, 0, 1), (1, 0, -1), (0, 1, 1), (0, 1, -1)):
            o = (x + dx, y + dy, z + dz)
            if o in cells:
                a = (x + dx, y, z) if dx else (x, y + dy, z)
                b = (x, y + dy, z) if dx and dy else (x, y, z + dz)
                if dx and dz:
                    a, b = (x + dx, y, z), (x, y, z + dz)
                if dy and dz:
                    a, b = (x, y + dy, z), (x, y, z + dz)
                if a not in cells and b not in cells:
                    edges.append((c, o))
    # vertex check: for every lattice vertex, filled and empty cells of its 2x2x2 block
    # must each be face-connected within the block
    verts = set()
    for (x, y, z) in cells:
        for dx in (0, 1):
            for dy in (0, 1):
                for dz in (0, 1):
                    verts.add((x + dx, y + dy, z + dz))
    for (x, y, z) in verts:
        block = [(x - 1 + dx, y - 1 + dy, z - 1 + dz) for dx in (0, 1) for dy in (0, 1) for dz in (0, 1)]
        full = [b for b in block if b in cells]
        empty = [b for b in block if b not in cells]
        if not full or not empty:
            continue
        if not connected(full) or not connected(empty):
            corners.append(((x, y, z), full))
    return edges, corners


def connected(group):
    group = set(group)
    start = next(iter(group))
    seen = {start}
    stack = [start]
    while stack:
        c = stack.pop()
        for d in ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)):
            o = (c[0] + d[0], c[1] + d[1], c[2] + d[2])
            if o in group and o not in seen:
                seen.add(o)
                stack.append(o)
    return len(seen) == len(group)


def components(cells):
    left = set(cells)
    n = 0
    while left:
        start = left.pop()
        stack = [start]
        while stack:
            c = stack.pop()
            for d in ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)):
                o = (c[0] + d[0], c[1] + d[1], c[2] + d[2])
                if o in left:
                    left.remove(o)
                    stack.append(o)
        n += 1
    return n


def surface(cells):
    """boundary squares as (vertex tuple of 4 lattice points)."""
    squares = []
    for (x, y, z) in cells:
        for a in range(3):
            for s in (-1, 1):
                o = [x, y, z]
                o[a] += s
                if tuple(o) in cells:
                    continue
                b, c = (a + 1) % 3, (a + 2) % 3
                base = [x, y, z]
                if s > 0:
                    base[a] += 1
                q = []
                for (db, dc) in ((0, 0), (1, 0), (1, 1), (0, 1)):
                    p = list(base)
                    p[b] += db
                    p[c] += dc
                    q.append(tuple(p))
                squares.append(q)
    return squares


def euler(cells):
    sq = surface(cells)
    V, E = set(), set()
    for q in sq:
        for i in range(4):
            V.add(q[i])
            e = (q[i], q[(i + 1) % 4])
            E.add(tuple(sorted(e)))
    return len(V) - len(E) + len(sq), len(sq)


def cmd_check(path):
    d, cells = load_pc(path)
    edges, corners = problems(cells)
    chi, nsq = euler(cells)
    ncomp = components(cells)
    print('%s: %d cells, %d squares, %d components, Euler %d (genus %s)' % (
        path, len(cells), nsq, ncomp, chi, (2 * ncomp - chi) / 2 if not edges and not corners else '?'))
    for a, b in edges:
        print('  edge-only contact: %s %s' % (list(a), list(b)))
    for v, full in corners:
        print('  non-manifold lattice vertex %s (filled around it: %s)' % (list(v), [list(f) for f in full]))
    return 0 if not edges and not corners and ncomp == 1 else 1


def repair(cells):
    cells = set(cells)
    for _ in range(1000):
        edges, corners = problems(cells)
        if not edges and not corners:
            return cells
        if edges:
            a, b = edges[0]
            # fill one of the two cells that complete the contact
            cand = []
            for axis in range(3):
                if a[axis] != b[axis]:
                    c = list(a)
                    c[axis] = b[axis]
                    cand.append(tuple(c))
            cells.add(cand[0])
        else:
            v, full = corners[0]
            x, y, z = v
            block = [(x - 1 + dx, y - 1 + dy, z - 1 + dz) for dx in (0, 1) for dy in (0, 1) for dz in (0, 1)]
            empty = [b for b in block if b not in cells]
            # add the empty cell with the most filled face neighbours
            def score(e):
                return sum(1 for d in ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1))
                           if (e[0] + d[0], e[1] + d[1], e[2] + d[2]) in cells)
            empty.sort(key=score, reverse=True)
            cells.add(empty[0])
    return cells


def print_slices(cells, axis, occ=None):
    if not cells:
        return
    lo = [min(c[a] for c in cells) for a in range(3)]
    hi = [max(c[a] for c in cells) for a in range(3)]
    if occ:
        lo = [min(lo[a], min(c[a] for c in occ)) for a in range(3)]
        hi = [max(hi[a], max(c[a] for c in occ)) for a in range(3)]
    a = 'xyz'.index(axis)
    # rows: the next-higher axis shown top-down, columns: the other
    if a == 1:
        ra, ca = 2, 0
    elif a == 0:
        ra, ca = 1, 2
    else:
        ra, ca = 1, 0
    for s in range(hi[a], lo[a] - 1, -1) if a == 1 else range(lo[a], hi[a] + 1):
        print('%s = %d   (rows %s from %d down, columns %s from %d)' % (axis, s, 'xyz'[ra], hi[ra], 'xyz'[ca], lo[ca]))
        for r in range(hi[ra], lo[ra] - 1, -1):
            row = ''
            for cc in range(lo[ca], hi[ca] + 1):
                key = [0, 0, 0]
                key[a], key[ra], key[ca] = s, r, cc
                key = tuple(key)
                if occ is not None:
                    f = occ.get(key, 0.0)
                    ch = '.' if f == 0 else str(min(9, int(f * 10)))
                    row += ('[' + ch + ']') if key in cells else (' ' + ch + ' ')
                else:
                    row += '#' if key in cells else '.'
            print('  %3d %s' % (r, row))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('cmd')
    ap.add_argument('args', nargs='*')
    ap.add_argument('--cell', type=float)
    ap.add_argument('--origin', type=float, nargs=3)
    ap.add_argument('--sub', type=int, default=3)
    ap.add_argument('--thresh', type=float, default=0.5)
    ap.add_argument('--axis', default='y')
    ap.add_argument('-o', '--output')
    o = ap.parse_args()
    if o.cmd == 'info':
        v, t = load_mesh(o.args[0])
        lo, hi = bbox(v, t)
        print('%d vertices, %d triangles; bbox %s .. %s; size %s' % (
            len(v), len(t), [round(x, 5) for x in lo], [round(x, 5) for x in hi],
            [round(hi[a] - lo[a], 5) for a in range(3)]))
    elif o.cmd == 'voxelize':
        v, t = load_mesh(o.args[0])
        lo, hi = bbox(v, t)
        origin = o.origin or [lo[a] for a in range(3)]
        dims = [int(math.ceil((hi[a] - origin[a]) / o.cell)) + 1 for a in range(3)]
        occ = occupancy(v, t, origin, o.cell, dims, o.sub)
        cells = set(k for k, f in occ.items() if f >= o.thresh)
        # shift to non-negative indices starting at 0
        m = [min(c[a] for c in cells) for a in range(3)]
        cells = set((c[0] - m[0], c[1] - m[1], c[2] - m[2]) for c in cells)
        origin = [origin[a] + m[a] * o.cell for a in range(3)]
        save_pc(o.output, o.cell, origin, cells)
        print('%d cells, origin %s' % (len(cells), origin))
    elif o.cmd == 'occupancy':
        v, t = load_mesh(o.args[0])
        d, cells = load_pc(o.args[1])
        lo, hi = bbox(v, t)
        origin = d['origin']
        cell = d['cell_size']
        # grid starting at a whole number of cells below the mesh
        m = [int(math.floor((lo[a] - origin[a]) / cell)) for a in range(3)]
        gorigin = [origin[a] + m[a] * cell for a in range(3)]
        dims = [int(math.ceil((hi[a] - gorigin[a]) / cell)) + 1 for a in range(3)]
        occ = occupancy(v, t, gorigin, cell, dims, o.sub)
        occ = {(c[0] + m[0], c[1] + m[1], c[2] + m[2]): f for c, f in occ.items()}
        print_slices(cells, o.axis, occ)
    elif o.cmd == 'slices':
        d, cells = load_pc(o.args[0])
        print_slices(cells, o.axis)
    elif o.cmd == 'check':
        sys.exit(cmd_check(o.args[0]))
    elif o.cmd == 'repair':
        d, cells = load_pc(o.args[0])
        cells = repair(cells)
        save_pc(o.output, d['cell_size'], d['origin'], cells)
        print('%d cells' % len(cells))
    else:
        sys.exit('unknown command ' + o.cmd)


if __name__ == '__main__':
    main()
