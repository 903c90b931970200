"""imatch's call path after the issue-27 speed work (engineer match, third round).

What changed and is pinned here: the template's mean is taken out by the kernel
(``_match.zncc_template``, NumPy's pairwise ``np.add.reduce`` order), the FFT path transforms
its columns in place in arrays kept between calls (zero rows refilled at every call) and writes
the correlations into the template spectra's memory, the pocketfft binding is called with
positional arguments, the kernel module is kept per backend, and ``im2`` is checked once when
it is ``im1``. Each must leave the scores' bits as the plain pipeline written out below gives
them (public scipy.fft, fresh arrays, NumPy's own sums).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import fft

import mvt
from mvt import _kernels
from mvt._kernels import load
from mvt.matching import similarity


def _template_ref(traw: np.ndarray) -> np.ndarray:
    return traw - np.add.reduce(traw) / traw.size


@pytest.mark.parametrize("th,tw", [(1, 1), (1, 7), (2, 3), (3, 3), (7, 1), (9, 9), (11, 12),
                                   (15, 15), (16, 16), (31, 31), (41, 41), (17, 63)])
def test_zncc_template_takes_numpys_mean_to_the_bit(backend, th, tw):
    # sizes on both sides of the pairwise sum's blocks (8 interleaved sums, 128 a block, halves
    # split at multiples of 8) and magnitudes where the summation order shows in the last bits
    k = load("_match", backend)
    rng = np.random.default_rng(th * 100 + tw)
    for traw in (rng.integers(0, 256, th * tw) * 1.0,
                 rng.standard_normal(th * tw) * 1e3 + 1e6,
                 rng.standard_normal(th * tw) * 10.0 ** rng.uniform(-8, 8, th * tw),
                 np.full(th * tw, -0.0)):
        want = _template_ref(traw)
        rows = np.full((4 + th + 2, tw + 3), 7.0)  # what the kernel must leave alone stays 7
        got = traw.copy()
        k.zncc_template(got, np.int64(th), np.int64(tw), rows, np.int64(4))
        assert got.tobytes() == want.tobytes()
        assert rows[4:4 + th, :tw].tobytes() == want.reshape(th, tw)[::-1, ::-1].tobytes()
        rows[4:4 + th, :tw] = 7.0
        assert np.all(rows == 7.0)
        # no rows (the direct path's call), or too few: the mean only, nothing written
        for small, r0 in ((np.zeros((0, 0)), 0), (np.full((th + 3, tw), 7.0), 4),
                          (np.full((th + 4, max(tw - 1, 0)), 7.0), 4)):
            got = traw.copy()
            k.zncc_template(got, np.int64(th), np.int64(tw), small, np.int64(r0))
            assert got.tobytes() == want.tobytes() and np.all(small == 7.0)


def _reference_imatch(im1, im2, x, y, w2, search):
    """imatch's FFT-path pipeline written out with public scipy.fft and fresh arrays; the
    kernel only normalises (tests/test_matching.py checks it against the definition)."""
    xmin, xmax, ymin, ymax = (-search, search, -search, search) if np.isscalar(search) \
        else search
    th = tw = 2 * w2 + 1
    traw = np.asarray(im1)[y - w2:y + w2 + 1, x - w2:x + w2 + 1].astype(np.float64).ravel()
    region = np.asarray(im2)[y + ymin - w2:y + ymax + w2 + 1,
                             x + xmin - w2:x + xmax + w2 + 1].astype(np.float64)
    tv = _template_ref(traw)
    tss = float(np.vdot(tv, tv))
    if tss <= 1e-12 * float(np.vdot(traw, traw)):
        tss = 0.0
    rh, rw = region.shape
    n0, n1 = fft.next_fast_len(rh, real=True), fft.next_fast_len(rw, real=True)
    m, d = n1 // 2 + 1, n0 - rh
    rows = np.zeros((rh + th, n1))
    rows[:rh, :rw] = region
    rows[rh:, :tw] = tv.reshape(th, tw)[::-1, ::-1]
    spec = np.zeros((2, n0, m), np.complex128)
    spec.reshape(2 * n0, m)[d:n0 + th] = fft.rfft(rows, axis=1)
    both = fft.fft(spec, axis=1)
    num = fft.irfft(fft.ifft(both[0] * both[1], axis=0)[d + th - 1:], n1, axis=1)
    s = np.empty((ymax - ymin + 1, xmax - xmin + 1))
    load("_match").zncc_normalise(np.ascontiguousarray(num), np.int64(tw - 1), tss,
                                  np.ascontiguousarray(rows[:rh]), np.int64(th), np.int64(tw),
                                  s)
    j, i = divmod(int(s.T.argmax()), s.shape[0])
    return np.array((xmin + j, ymin + i, s[i, j]), float), s


def test_fft_path_bits_equal_the_plain_pipeline_across_calls():
    # kept arrays (columns transformed in place, zero rows refilled), layouts changing from
    # call to call, a call that fails after its region went into the arrays, dtypes
    rng = np.random.default_rng(27)
    im = rng.integers(0, 256, (260, 250)).astype(np.uint8)
    calls = [(125, 125, 15, 40), (120, 130, 15, 40), (125, 125, 12, 32), (125, 125, 15, 40),
             (100, 110, 15, [-30, 41, -33, 28]), (128, 124, 20, 60), (125, 125, 15, 40)]
    bad = im.astype(float)
    bad[125, 125] = np.inf
    for k, (x, y, w2, search) in enumerate(calls):
        assert not similarity._direct_is_quicker(81, 111, 961)   # these searches: FFT
        src = im if k % 2 else im.astype(np.float64)
        other = np.roll(im, (k, -k), axis=(0, 1))
        xm, s = mvt.imatch(src, other, x, y, w2, search)
        want_xm, want_s = _reference_imatch(src, other, x, y, w2, search)
        assert s.tobytes() == want_s.tobytes() and xm.tobytes() == want_xm.tobytes()
        assert xm[:2].tolist() == [-k, k] and xm[2] == pytest.approx(1, abs=1e-9)
        with pytest.raises(ValueError, match="NaN or infinite"):
            mvt.imatch(im, bad, x, y, w2, search)


def test_fft_path_ties_flat_windows_and_borders():
    rng = np.random.default_rng(5)
    im = rng.integers(0, 256, (140, 150)).astype(np.uint8)
    flat = np.full((140, 150), 9, np.uint8)
    # every window of im2 flat: all -1, the first offset (smallest dx, then dy) wins
    xm, s = mvt.imatch(im, flat, 70, 70, 15, 40)
    assert not similarity._direct_is_quicker(*s.shape, 961)
    assert np.all(s == -1) and xm.tolist() == [-40, -40, -1]
    # a flat template: -1 everywhere too, on the FFT path and on the direct one
    assert np.all(mvt.imatch(flat, im, 70, 70, 15, 40).s == -1)
    assert np.all(mvt.imatch(flat, im, 70, 70, 3, 2).s == -1)
    # the searched windows reach every border of im2 exactly
    x, y, w2 = 75, 70, 15
    search = [-(x - w2), 149 - w2 - x, -(y - w2), 139 - w2 - y]
    shifted = np.roll(im, (3, -2), axis=(0, 1))
    xm, s = mvt.imatch(im, shifted, x, y, w2, search)
    assert s.shape == (110, 120) and xm[:2].tolist() == [-2, 3]
    want_xm, want_s = _reference_imatch(im, shifted, x, y, w2, search)
    assert s.tobytes() == want_s.tobytes() and xm.tobytes() == want_xm.tobytes()
    with pytest.raises(ValueError, match="outside im2"):
        mvt.imatch(im, shifted, x, y, w2, [search[0] - 1, *search[1:]])
    # tiny: a 1x1 template (no variation: -1) and a single offset
    assert mvt.imatch(im, im, 70, 70, 0, 3).s.tolist() == [[-1.0] * 7] * 7
    xm, s = mvt.imatch(im, im, 70, 70, 4, 0)
    assert s.shape == (1, 1) and xm.tolist() == [0, 0, pytest.approx(1, abs=1e-12)]


def test_imatch_on_each_backend_gives_the_same_bits(backend, monkeypatch):
    # the kernel module imatch keeps is the one of the backend in use
    rng = np.random.default_rng(8)
    im = rng.random((90, 90)) * 255
    shifted = np.roll(im, (2, -1), axis=(0, 1))
    small = backend == "python"  # the interpreted kernels: a small case only
    cases = [(45, 45, 3, 4)] if small else [(45, 45, 3, 4), (45, 45, 12, 30)]
    want = [mvt.imatch(im, shifted, *c) for c in cases]
    monkeypatch.setattr(similarity, "_KERNEL", {})
    monkeypatch.setattr(_kernels, "BACKEND", backend)
    for c, w in zip(cases, want, strict=True):
        got = mvt.imatch(im, shifted, *c)
        assert got.s.tobytes() == w.s.tobytes() and got.xm.tobytes() == w.xm.tobytes()
    assert similarity._KERNEL[backend] is load("_match", backend)


def test_same_image_twice_and_the_callers_arrays():
    rng = np.random.default_rng(3)
    im = rng.random((80, 80)) * 100
    keep = im.copy()
    a = mvt.imatch(im, im, 40, 40, 5, 6)
    b = mvt.imatch(im, im.copy(), 40, 40, 5, 6)
    assert a.s.tobytes() == b.s.tobytes() and a.xm.tobytes() == b.xm.tobytes()
    assert np.array_equal(im, keep)  # the template's mean is taken out of a copy
    c = mvt.imatch(im, im, 40, 40, 15, 24)   # the FFT path
    assert c.xm.tolist() == [0, 0, pytest.approx(1, abs=1e-12)] and np.array_equal(im, keep)
    with pytest.raises(ValueError, match="imatch.*'im2'.*2-D"):
        mvt.imatch(im, np.zeros((4, 4, 3)), 40, 40, 5, 6)
    with pytest.raises(TypeError, match="imatch.*'im2'"):
        mvt.imatch(im, "image", 40, 40, 5, 6)


def test_a_binding_that_refuses_the_calls_falls_back_to_scipy_fft(monkeypatch):
    # the binding is private and called by position: a scipy whose binding takes other
    # arguments is found out on the first call and the public functions give the same bits
    import scipy.fft._pocketfft as pf

    class Refusing:
        def __getattr__(self, name):
            def call(*args, **kwargs):
                raise TypeError(f"{name}: incompatible function arguments")
            return call

    rng = np.random.default_rng(6)
    im = rng.random((150, 150)) * 255
    want = mvt.imatch(im, np.roll(im, (4, 1), axis=(0, 1)), 75, 75, 15, 32)
    monkeypatch.setattr(similarity, "_POCKETFFT", False)  # not looked for yet
    monkeypatch.setattr(pf, "pypocketfft", Refusing())
    got = mvt.imatch(im, np.roll(im, (4, 1), axis=(0, 1)), 75, 75, 15, 32)
    assert similarity._POCKETFFT is None
    assert got.s.tobytes() == want.s.tobytes() and got.xm.tobytes() == want.xm.tobytes()
