"""A plain-loop contact search, candidate by candidate: the reference for the vectorised
``admsel.simulate._contacts`` (same candidates, same order, same values)."""

from __future__ import annotations

import numpy as np

from admsel.geometry import rot, rot_t
from admsel.mechanics import unit_wrench
from admsel.simulate import _GAP, _PEN, _fixture, _vertex_vertex_axis


def contacts_reference(spec, pose):
    edges, corners = _fixture(spec)
    p, th = pose[:, :2], pose[:, 2]
    T = len(th)
    body = np.array([spec.part_vertices[k] for k in spec.part_order])
    nvert = body.shape[0]
    world = p[:, None, :] + rot(th[:, None], body[None, :, :])
    cands = []
    for p0, e, n, length, lo_end, hi_end in edges:  # part vertex on fixture edge
        rel = world - p0
        s = rel @ e
        g = rel @ n
        ok = (s > -lo_end) & (s < length + hi_end) & (g <= _GAP) & (g >= -_PEN)
        nb = rot_t(th, np.broadcast_to(n, (T, 2)))
        tb = rot_t(th, np.broadcast_to(e, (T, 2)))
        for i in range(nvert):
            r = np.broadcast_to(body[i], (T, 2))
            cands.append((np.where(ok[:, i], g[:, i], np.inf), unit_wrench(r, nb), unit_wrench(r, tb),
                          np.broadcast_to(n, (T, 2))))
    orient = spec.orientation()
    part_edges = []
    for j in range(nvert):
        q0, q1 = body[j], body[(j + 1) % nvert]
        length = float(np.linalg.norm(q1 - q0))
        re = (q1 - q0) / length
        part_edges.append((q0, re, np.array([-re[1], re[0]]) * orient, length))
    for q0, re, m, length in part_edges:  # fixture corner on part edge
        for c, _, _ in corners:
            vb = rot_t(th, c - p)
            s = (vb - q0) @ re
            g = -((vb - q0) @ m)
            ok = (s > _GAP) & (s < length - _GAP) & (g <= _GAP) & (g >= -_PEN)
            r = q0 + s[:, None] * re
            push = rot(th, np.broadcast_to(m, (T, 2)))
            cands.append((np.where(ok, g, np.inf), unit_wrench(r, np.broadcast_to(m, r.shape)),
                          unit_wrench(r, np.broadcast_to(re, r.shape)), push))
    for i in range(nvert):  # part vertex at fixture corner
        P = world[:, i]
        r = np.broadcast_to(body[i], (T, 2))
        prev, nxt = world[:, (i - 1) % nvert], world[:, (i + 1) % nvert]
        for c, adj, nbrs in corners:
            near = np.linalg.norm(P - c, axis=1) <= _GAP + _PEN
            normals, tangents, gaps, valid = [], [], [], []
            for k in adj:
                _, e, n, _, _, _ = edges[k]
                normals.append(np.broadcast_to(n, (T, 2)))
                tangents.append(np.broadcast_to(e, (T, 2)))
                gaps.append((P - c) @ n)
                valid.append((((prev - P) @ n) >= -1e-12) & (((nxt - P) @ n) >= -1e-12))
                along = (P - c) @ e
                near &= (along <= _GAP) if np.array_equal(edges[k][0], c) else (along >= -_GAP)
            for j in ((i - 1) % nvert, i):
                q0, re, m, length = part_edges[j]
                o = -rot(th, np.broadcast_to(m, (T, 2)))
                normals.append(-o)
                tangents.append(rot(th, np.broadcast_to(re, (T, 2))))
                gaps.append(np.einsum("tj,tj->t", c - P, o))
                valid.append(np.all([o @ (d - c) >= -1e-12 for d in nbrs], axis=0))
                sc = np.einsum("tj,tj->t", rot_t(th, c - p) - q0, np.broadcast_to(re, (T, 2)))
                near &= (sc <= _GAP) if j == i else (sc >= length - _GAP)
            normals, tangents = np.stack(normals, 1), np.stack(tangents, 1)
            gap, k = _vertex_vertex_axis(np.stack(gaps, 1), np.stack(valid, 1))
            rows = np.arange(T)
            fw = normals[rows, k]
            ok = near & (gap <= _GAP) & (gap >= -_PEN)
            cands.append((np.where(ok, gap, np.inf), unit_wrench(r, rot_t(th, fw)),
                          unit_wrench(r, rot_t(th, tangents[rows, k])), fw))
    out = [np.stack([c[i] for c in cands], axis=1) for i in range(4)]
    # a fixture corner on a part edge and an end vertex of that edge on an edge at that corner are one
    # vertex-vertex approach: keep the closer of the two (trial by trial)
    n_ve, n_c = len(edges) * nvert, len(corners)
    gap = out[0]
    drop = np.zeros(gap.shape, bool)  # judged on the gaps found, dropped together
    for j in range(nvert):
        for ci, (_, adj, _) in enumerate(corners):
            i_ev = n_ve + j * n_c + ci
            for vert in (j, (j + 1) % nvert):
                for f in adj:
                    i_ve = f * nvert + vert
                    for t in range(T):
                        if np.isfinite(gap[t, i_ev]) and np.isfinite(gap[t, i_ve]):
                            drop[t, i_ev if gap[t, i_ev] > gap[t, i_ve] else i_ve] = True
    out[0] = np.where(drop, np.inf, gap)
    return tuple(out)
