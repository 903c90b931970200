"""The 5-point Laplacian stencil in one pass (mvt.filters.linear.ilaplace).

The wrapper passes one plane zero-padded by one pixel on every side, a C-contiguous float64
``(H+2, W+2)`` array with H, W >= 1 (MATLAB ``conv2(..., 'same')``'s zero border).
"""


#pythran export laplace(float64[:,:] order(C), float64[:,:] order(C))
def laplace(p, out):
    """out = ``conv2(im, [[0, -1, 0], [-1, 4, -1], [0, -1, 0]], 'same')`` of the unpadded image
    (``out``: ``(H, W)`` float64 from the wrapper)."""
    out[:] = (4.0 * p[1:-1, 1:-1] - p[:-2, 1:-1] - p[2:, 1:-1]) - p[1:-1, :-2] - p[1:-1, 2:]
