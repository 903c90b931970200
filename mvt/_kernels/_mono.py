"""Weighted sum of the three planes of an RGB image (mvt.monadic.ops.imono).

One pass over the interleaved pixels, no temporaries when compiled. The wrapper passes a
C-contiguous (H, W, 3) array of an exported dtype and Python floats.
"""


#pythran export mono(uint8[:,:,:] order(C), float64, float64, float64)
#pythran export mono(uint16[:,:,:] order(C), float64, float64, float64)
#pythran export mono(float64[:,:,:] order(C), float64, float64, float64)
def mono(rgb, wr, wg, wb):
    return wr * rgb[:, :, 0] + wg * rgb[:, :, 1] + wb * rgb[:, :, 2]
