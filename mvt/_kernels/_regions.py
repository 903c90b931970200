"""Kernel: which region of a label image encloses which, from its region adjacency graph.

Hot because a label image of 2048x2048 pixels may have hundreds of thousands of regions and
many repeated adjacent pairs. The wrapper ``mvt.segmentation.label.ilabel`` passes the pairs of
different labels of touching runs (and the pairs (0, label) along the border, 0 being the world
outside the image) from the labelling kernel ``_label``, as two int64 arrays with values 0..n;
repeated pairs are dropped here.

:func:`enclosure` builds the undirected graph, its dominator tree seen from node 0 (Cooper,
Harvey and Kennedy's iterative algorithm) and, from it, the region enclosing each region.
"""

#pythran export enclosure(int64[:], int64[:], int)
import numpy as np


def enclosure(pa, pb, n):
    """The enclosing region of regions 1..n, given the adjacent pairs ``(pa[e], pb[e])``.

    Returns an int32 array of length n + 1 (entry 0 unused): ``parent[i] = j`` when region j is
    the immediate dominator of region i seen from the border node 0 (every chain of adjacent
    regions from the border to i passes through j) and every other neighbour of i lies inside i
    (is dominated by i); otherwise 0.
    """
    m = pa.shape[0]
    # undirected adjacency lists (CSR)
    start = np.zeros(n + 2, dtype=np.int64)
    for e in range(m):
        start[pa[e] + 1] += 1
        start[pb[e] + 1] += 1
    for i in range(n + 1):
        start[i + 1] += start[i]
    fill = np.zeros(n + 1, dtype=np.int64)
    for i in range(n + 1):
        fill[i] = start[i]
    adj = np.zeros(2 * m, dtype=np.int64)
    for e in range(m):
        a = pa[e]
        b = pb[e]
        adj[fill[a]] = b
        fill[a] += 1
        adj[fill[b]] = a
        fill[b] += 1
    # drop repeated neighbours (a region boundary gives one pair per pixel or run): the
    # dominator iteration below walks every list many times
    mark = np.zeros(n + 1, dtype=np.int64)
    t = 0
    lo = start[0]
    for v in range(n + 1):
        hi = start[v + 1]
        start[v] = t
        for e in range(lo, hi):
            u = adj[e]
            if mark[u] != v + 1:
                mark[u] = v + 1
                adj[t] = u
                t += 1
        lo = hi
    start[n + 1] = t
    # depth-first postorder from the border node 0
    po = np.zeros(n + 1, dtype=np.int64)
    order = np.zeros(n + 1, dtype=np.int64)  # nodes by increasing postorder number
    seen = np.zeros(n + 1, dtype=np.int64)
    stack = np.zeros(n + 1, dtype=np.int64)
    pos = np.zeros(n + 1, dtype=np.int64)
    top = 0
    pos[0] = start[0]
    seen[0] = 1
    count = 0
    while top >= 0:
        v = stack[top]
        if pos[top] < start[v + 1]:
            u = adj[pos[top]]
            pos[top] += 1
            if seen[u] == 0:
                seen[u] = 1
                top += 1
                stack[top] = u
                pos[top] = start[u]
        else:
            po[v] = count
            order[count] = v
            count += 1
            top -= 1
    # immediate dominators, iterating in reverse postorder until nothing changes
    idom = np.zeros(n + 1, dtype=np.int64)
    for i in range(n + 1):
        idom[i] = -1
    idom[0] = 0
    changed = 1
    while changed == 1:
        changed = 0
        for k in range(count - 2, -1, -1):
            v = order[k]
            new = -1
            for e in range(start[v], start[v + 1]):
                p = adj[e]
                if idom[p] != -1:
                    if new == -1:
                        new = p
                    else:
                        x = p
                        y = new
                        while x != y:
                            while po[x] < po[y]:
                                x = idom[x]
                            while po[y] < po[x]:
                                y = idom[y]
                        new = x
            if idom[v] != new:
                idom[v] = new
                changed = 1
    # preorder interval of every node of the dominator tree: u lies below v when
    # tin[v] <= tin[u] < tout[v]
    cstart = np.zeros(n + 2, dtype=np.int64)
    for v in range(1, n + 1):
        cstart[idom[v] + 1] += 1
    for i in range(n + 1):
        cstart[i + 1] += cstart[i]
    for i in range(n + 1):
        fill[i] = cstart[i]
    child = np.zeros(n + 1, dtype=np.int64)
    for v in range(1, n + 1):
        child[fill[idom[v]]] = v
        fill[idom[v]] += 1
    tin = np.zeros(n + 1, dtype=np.int64)
    tout = np.zeros(n + 1, dtype=np.int64)
    top = 0
    stack[0] = 0
    pos[0] = cstart[0]
    clock = 1
    while top >= 0:
        v = stack[top]
        if pos[top] < cstart[v + 1]:
            u = child[pos[top]]
            pos[top] += 1
            tin[u] = clock
            clock += 1
            top += 1
            stack[top] = u
            pos[top] = cstart[u]
        else:
            tout[v] = clock
            top -= 1
    parent = np.zeros(n + 1, dtype=np.int32)
    for v in range(1, n + 1):
        d = idom[v]
        if d != 0:
            ok = 1
            for e in range(start[v], start[v + 1]):
                u = adj[e]
                if u != d and (tin[u] < tin[v] or tin[u] >= tout[v]):
                    ok = 0
            if ok == 1:
                parent[v] = d
    return parent
