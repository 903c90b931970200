"""The NumPy backend of :mod:`mvt._kernels._regions`: the region adjacency graph is built and
its repeated pairs dropped by NumPy (``numpy.unique``); the dominator tree of that much smaller
graph (one entry per pair of touching regions, not per touching run) is then computed by the
kernel's algorithm on Python lists. The immediate dominators, and so the result, do not depend
on the order of the neighbours: identical results.
"""

from __future__ import annotations

import numpy as np

__all__ = ["enclosure"]


def enclosure(pa: np.ndarray, pb: np.ndarray, n: int) -> np.ndarray:
    """The enclosing region of regions 1..n (int32, entry 0 unused), as
    ``_regions.enclosure``."""
    n = int(n)
    a = np.concatenate([pa, pb]).astype(np.int64)
    b = np.concatenate([pb, pa]).astype(np.int64)
    key = np.unique(a * (n + 1) + b)
    src, dst = np.divmod(key, n + 1)
    start = np.searchsorted(src, np.arange(n + 2)).tolist()
    adj = dst.tolist()
    # depth-first postorder from the border node 0 (iterative)
    po = [0] * (n + 1)
    order = []
    seen = [False] * (n + 1)
    seen[0] = True
    stack = [0]
    pos = [start[0]]
    while stack:
        v = stack[-1]
        if pos[-1] < start[v + 1]:
            u = adj[pos[-1]]
            pos[-1] += 1
            if not seen[u]:
                seen[u] = True
                stack.append(u)
                pos.append(start[u])
        else:
            po[v] = len(order)
            order.append(v)
            stack.pop()
            pos.pop()
    idom = [-1] * (n + 1)
    idom[0] = 0
    changed = True
    while changed:
        changed = False
        for v in reversed(order[:-1]):
            new = -1
            for p in adj[start[v]:start[v + 1]]:
                if idom[p] != -1:
                    if new == -1:
                        new = p
                    else:
                        x, y = p, new
                        while x != y:
                            while po[x] < po[y]:
                                x = idom[x]
                            while po[y] < po[x]:
                                y = idom[y]
                        new = x
            if idom[v] != new:
                idom[v] = new
                changed = True
    # preorder intervals of the dominator tree: u lies below v when tin[v] <= tin[u] < tout[v]
    children: list[list[int]] = [[] for _ in range(n + 1)]
    for v in range(1, n + 1):
        if idom[v] >= 0:
            children[idom[v]].append(v)
    tin = [0] * (n + 1)
    tout = [0] * (n + 1)
    clock = 1
    stack = [0]
    pos = [0]
    while stack:
        v = stack[-1]
        if pos[-1] < len(children[v]):
            u = children[v][pos[-1]]
            pos[-1] += 1
            tin[u] = clock
            clock += 1
            stack.append(u)
            pos.append(0)
        else:
            tout[v] = clock
            stack.pop()
            pos.pop()
    parent = np.zeros(n + 1, dtype=np.int32)
    for v in range(1, n + 1):
        d = idom[v]
        if d > 0 and all(u == d or tin[v] <= tin[u] < tout[v]
                         for u in adj[start[v]:start[v + 1]]):
            parent[v] = d
    return parent
