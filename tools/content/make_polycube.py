#!/usr/bin/env python3
"""Builds a content polycube: voxelise the mesh (pcube.py), tidy the cells, apply the
hand edits of the model's recipe, repair edge/corner-only contacts, check, write.

  make_polycube.py RECIPE.json -o OUT.polycube.json

A recipe: {"mesh": "...", "cell": S, "origin": [x,y,z], "sub": N, "thresh": T,
           "tidy": true, "add": [box...], "remove": [box...], "protect": [box...]}
where a box is [i0, j0, k0, i1, j1, k1] (inclusive cell ranges in the recipe's grid).
Edits run in the order: voxelise, tidy, remove, add, keep the largest component, repair.
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pcube  # noqa: E402

N6 = ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1))


def box_cells(b):
    lo = [min(b[a], b[a + 3]) for a in range(3)]
    hi = [max(b[a], b[a + 3]) for a in range(3)]
    return set((i, j, k) for i in range(lo[0], hi[0] + 1) for j in range(lo[1], hi[1] + 1)
               for k in range(lo[2], hi[2] + 1))


def nb(c, cells):
    return sum(1 for d in N6 if (c[0] + d[0], c[1] + d[1], c[2] + d[2]) in cells)


def tidy(cells, protect):
    cells = set(cells)
    for _ in range(10):
        changed = False
        for c in list(cells):
            if c not in protect and nb(c, cells) <= 1:
                cells.discard(c)
                changed = True
        cand = set()
        for c in cells:
            for d in N6:
                o = (c[0] + d[0], c[1] + d[1], c[2] + d[2])
                if o not in cells:
                    cand.add(o)
        for o in cand:
            if nb(o, cells) >= 4:
                cells.add(o)
                changed = True
        if not changed:
            break
    return cells


def largest(cells):
    left = set(cells)
    best = set()
    while left:
        s = left.pop()
        comp = {s}
        st = [s]
        while st:
            c = st.pop()
            for d in N6:
                o = (c[0] + d[0], c[1] + d[1], c[2] + d[2])
                if o in left:
                    left.remove(o)
                    comp.add(o)
                    st.append(o)
        if len(comp) > len(best):
            best = comp
    return best


def fit(verts, tris, origin, cell, cells, sub=3):
    lo, hi = pcube.bbox(verts, tris)
    m = [int(math.floor((lo[a] - origin[a]) / cell)) - 1 for a in range(3)]
    g = [origin[a] + m[a] * cell for a in range(3)]
    dims = [int(math.ceil((hi[a] - g[a]) / cell)) + 2 for a in range(3)]
    occ = pcube.occupancy(verts, tris, g, cell, dims, sub)
    occ = {(c[0] + m[0], c[1] + m[1], c[2] + m[2]): f for c, f in occ.items()}
    inter = sum(occ.get(c, 0.0) for c in cells)
    vm = sum(occ.values())
    union = vm + len(cells) - inter
    return inter / union, occ


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('recipe')
    ap.add_argument('-o', '--output', required=True)
    ap.add_argument('--slices', action='store_true')
    o = ap.parse_args()
    r = json.load(open(o.recipe))
    verts, tris = pcube.load_mesh(r['mesh'])
    cell = r['cell']
    origin = r['origin']
    lo, hi = pcube.bbox(verts, tris)
    m = [int(math.floor((lo[a] - origin[a]) / cell)) - 1 for a in range(3)]
    g = [origin[a] + m[a] * cell for a in range(3)]
    dims = [int(math.ceil((hi[a] - g[a]) / cell)) + 2 for a in range(3)]
    occ = pcube.occupancy(verts, tris, g, cell, dims, r.get('sub', 4))
    occ = {(c[0] + m[0], c[1] + m[1], c[2] + m[2]): f for c, f in occ.items()}
    cells = set(c for c, f in occ.items() if f >= r.get('thresh', 0.5))
    protect = set()
    for b in r.get('protect', []):
        protect |= box_cells(b)
    if r.get('tidy', True):
        cells = tidy(cells, protect)
    for b in r.get('remove', []):
        cells -= box_cells(b)
    for b in r.get('add', []):
        cells |= box_cells(b)
    cells = largest(cells)
    cells = pcube.repair(cells)
    inter = sum(occ.get(c, 0.0) for c in cells)
    vm = sum(occ.values())
    iou = inter / (vm + len(cells) - inter)
    # normalise to non-negative indices
    mn = [min(c[a] for c in cells) for a in range(3)]
    shifted = set((c[0] - mn[0], c[1] - mn[1], c[2] - mn[2]) for c in cells)
    norigin = [origin[a] + mn[a] * cell for a in range(3)]
    extra = {"base_split": r["base_split"]} if "base_split" in r else None
    pcube.save_pc(o.output, cell, norigin, shifted, extra)
    print('%d cells (recipe grid offset %s), volume IoU with the mesh %.3f' % (len(cells), mn, iou))
    if o.slices:
        pcube.print_slices(cells, r.get('axis', 'y'), occ)
    sys.exit(pcube.cmd_check(o.output))


if __name__ == '__main__':
    main()
