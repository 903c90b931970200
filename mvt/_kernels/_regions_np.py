"""The NumPy backend of :mod:`mvt._kernels._regions`: the region adjacency graph is built and
its repeated pairs dropped by NumPy (``numpy.unique``); the dominator tree of that much smaller
graph (one entry per pair of touching regions, not per touching run) is then found by one
depth-first search on Python lists: in an undirected graph a region's dominators are the cut
vertices between it and the border (Hopcroft-Tarjan low points), a single pass where the
kernel iterates Cooper, Harvey and Kennedy's algorithm to a fixed point. The immediate
dominators are unique, so the result is the kernel's.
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
    # One depth-first search from the border node 0 (Hopcroft-Tarjan low points). In an
    # undirected graph, an ancestor u of v dominates v when the subtree of u's child c on the
    # way to v has no edge to above u (low[c] >= disc[u]); so the immediate dominator of v is
    # its tree parent when that holds for v, else its parent's immediate dominator.
    disc = [-1] * (n + 1)
    low = [0] * (n + 1)
    tree = [-1] * (n + 1)
    order = [0]
    disc[0] = 0
    stack = [0]
    pos = [start[0]]
    while stack:
        v = stack[-1]
        e = pos[-1]
        if e < start[v + 1]:
            pos[-1] = e + 1
            u = adj[e]
            if disc[u] < 0:
                disc[u] = low[u] = len(order)
                order.append(u)
                tree[u] = v
                stack.append(u)
                pos.append(start[u])
            elif u != tree[v] and disc[u] < low[v]:
                low[v] = disc[u]
        else:
            stack.pop()
            pos.pop()
            p = tree[v]
            if p >= 0 and low[v] < low[p]:
                low[p] = low[v]
    idom = [-1] * (n + 1)
    idom[0] = 0
    for v in order[1:]:
        p = tree[v]
        idom[v] = 0 if p == 0 else (p if low[v] >= disc[p] else idom[p])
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
    # a region encloses its neighbours when each (but its dominator) lies below it
    d = np.array(idom, dtype=np.int64)
    tin_, tout_ = np.array(tin), np.array(tout)
    ok = (dst == d[src]) | ((tin_[src] <= tin_[dst]) & (tin_[dst] < tout_[src]))
    bad = np.bincount(src[~ok], minlength=n + 1)
    parent = np.where((d > 0) & (bad == 0), d, 0).astype(np.int32)
    parent[0] = 0
    return parent
