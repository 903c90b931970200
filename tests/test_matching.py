"""zncc, isimilarity, imatch, subpixel (manual: zncc, isimilarity, imatch, subpixel)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import mvt
from mvt._kernels import load


def _camera():
    return mvt.loadpgm(mvt.data.path("camera.pgm"))


def _zncc_def(a, b):
    a = np.asarray(a, float) - np.mean(a)
    b = np.asarray(b, float) - np.mean(b)
    return float((a * b).sum() / np.sqrt((a * a).sum() * (b * b).sum()))


def test_zncc_values():
    a = np.array([[1, 5, 2], [7, 3, 9], [4, 4, 0]])
    b = np.array([[2, 1, 8], [6, 6, 3], [5, 0, 9]])
    assert mvt.zncc(a, b) == pytest.approx(_zncc_def(a, b), abs=1e-15)
    assert mvt.zncc(a, a) == 1.0
    assert mvt.zncc(a, -a) == -1.0
    assert mvt.zncc(a.astype(np.uint8), a.astype(np.uint8)) == 1.0  # no uint8 wrap-around
    # a constant patch has no defined ZNCC: 0, as Release 2 (documented)
    assert mvt.zncc(a, np.full((3, 3), 7)) == 0.0
    assert mvt.zncc(np.zeros((3, 3)), np.zeros((3, 3))) == 0.0


@given(arrays(np.float64, (5, 5), elements=st.floats(0, 255)),
       arrays(np.float64, (5, 5), elements=st.floats(0, 255)),
       st.floats(0.01, 100), st.floats(-1000, 1000))
def test_zncc_invariant_to_gain_and_offset(a, b, gain, offset):
    z = mvt.zncc(a, b)
    assert -1 <= z <= 1
    if np.ptp(a) > 1e-3 and np.ptp(b) > 1e-3:
        assert mvt.zncc(gain * a + offset, b) == pytest.approx(z, abs=1e-9)
        assert mvt.zncc(a, gain * b + offset) == pytest.approx(z, abs=1e-9)
        assert mvt.zncc(b, a) == pytest.approx(z, abs=1e-12)


def test_zncc_errors():
    with pytest.raises(ValueError, match="zncc.*same shape"):
        mvt.zncc(np.zeros((3, 3)), np.zeros((3, 4)))
    with pytest.raises(ValueError, match="zncc.*empty"):
        mvt.zncc(np.zeros((0, 3)), np.zeros((0, 3)))
    with pytest.raises(TypeError, match="zncc.*'A'"):
        mvt.zncc("abc", np.zeros(3))
    with pytest.raises(ValueError, match="zncc.*NaN"):
        mvt.zncc(np.array([1.0, np.nan]), np.zeros(2))


def test_isimilarity():
    im = _camera()
    im2 = im.astype(float) * 0.5 + 30
    assert mvt.isimilarity(im, im2, [100, 120], [100, 120], 5) == pytest.approx(1.0)
    v = mvt.isimilarity(im, im, [100, 120], [104, 118], 3)
    assert v == pytest.approx(_zncc_def(im[117:124, 97:104], im[115:122, 101:108]), abs=1e-12)
    # windows that leave either image: 0, as Release 2
    assert mvt.isimilarity(im, im, [2, 100], [100, 100], 3) == 0.0
    assert mvt.isimilarity(im, im, [3, 100], [100, 509], 3) == 0.0
    assert mvt.isimilarity(im, im, [509, 100], [100, 100], 3) == 0.0
    assert mvt.isimilarity(im, im, [3, 3], [508, 508], 3) != 0.0  # both just inside
    with pytest.raises(ValueError, match="isimilarity.*c1"):
        mvt.isimilarity(im, im, [1.5, 3], [3, 3], 1)
    with pytest.raises(ValueError, match="isimilarity.*w"):
        mvt.isimilarity(im, im, [5, 5], [5, 5], -1)


def test_imatch_manual_example():
    # the manual: imatch(lena, lena, 200, 200, 7, 7) gives xm = [0 0 1]; 0-based (199, 199)
    im = _camera()
    xm, s = mvt.imatch(im, im, 199, 199, 7, 7)
    np.testing.assert_array_equal(xm, [0, 0, 1])
    assert s.shape == (15, 15) and s[7, 7] == 1.0 and np.all(s <= 1)


def test_imatch_surface_against_definition():
    im = _camera().astype(float)
    im2 = np.roll(im, (3, -2), axis=(0, 1)) * 0.8 + 10
    x, y, w2 = 250, 180, 6
    xm, s = mvt.imatch(im, im2, x, y, w2, [-4, 5, -2, 6])
    assert s.shape == (9, 10)
    t = im[y - w2:y + w2 + 1, x - w2:x + w2 + 1]
    for i, dy in enumerate(range(-2, 7)):
        for j, dx in enumerate(range(-4, 6)):
            q = im2[y + dy - w2:y + dy + w2 + 1, x + dx - w2:x + dx + w2 + 1]
            assert s[i, j] == pytest.approx(_zncc_def(t, q), abs=1e-10)
    np.testing.assert_allclose(xm, [-2, 3, 1], atol=1e-12)


@settings(max_examples=40)
@given(st.integers(-6, 6), st.integers(-6, 6), st.integers(2, 8), st.integers(0, 2**31))
def test_imatch_recovers_a_known_shift(dx, dy, w2, seed):
    rng = np.random.default_rng(seed)
    im = rng.integers(0, 256, (60, 60)).astype(np.uint8)
    shifted = np.roll(im, (dy, dx), axis=(0, 1))  # content moves by (dx, dy)
    xm, s = mvt.imatch(im, shifted, 30, 30, w2, 7)
    assert xm[:2].tolist() == [dx, dy]
    assert xm[2] == pytest.approx(1.0, abs=1e-12)
    assert s.max() == xm[2]


def test_imatch_ties_and_flat_windows():
    im = np.zeros((30, 30))
    im2 = np.zeros((30, 30))
    im[13:18, 13:18] = np.arange(25).reshape(5, 5)
    # flat windows everywhere in im2: no ZNCC, every score is -1 and the first offset is taken
    xm, s = mvt.imatch(im, im2, 15, 15, 2, 3)
    assert np.all(s == -1) and xm.tolist() == [-3, -3, -1]
    # a flat template: -1 everywhere too
    xm, s = mvt.imatch(im2, im, 15, 15, 2, 3)
    assert np.all(s == -1)
    # two equal matches: the smallest dx wins (dx varies slowest, as Release 2)
    pat = np.random.default_rng(0).random((5, 5))
    a = np.zeros((40, 40))
    a[18:23, 18:23] = pat
    b = np.zeros((40, 40))
    b[20:25, 16:21] = pat   # dx = -2, dy = 2
    b[16:21, 22:27] = pat   # dx = 4, dy = -2
    xm, _ = mvt.imatch(a, b, 20, 20, 2, 5)
    assert xm[:2].tolist() == [-2, 2]


def test_imatch_errors():
    im = np.random.default_rng(1).random((40, 50))
    with pytest.raises(ValueError, match="imatch.*template.*leaves im1"):
        mvt.imatch(im, im, 2, 20, 3, 1)
    with pytest.raises(ValueError, match="imatch.*outside im2"):
        mvt.imatch(im, im, 45, 20, 3, 2)
    with pytest.raises(ValueError, match="imatch.*outside im2"):
        mvt.imatch(im, im[:25], 20, 20, 3, 2)
    with pytest.raises(ValueError, match="imatch.*search"):
        mvt.imatch(im, im, 20, 20, 3, [1, 2, 3])
    with pytest.raises(ValueError, match="imatch.*xmin <= xmax"):
        mvt.imatch(im, im, 20, 20, 3, [2, 1, 0, 0])
    with pytest.raises(ValueError, match="imatch.*search"):
        mvt.imatch(im, im, 20, 20, 3, -1)
    with pytest.raises(ValueError, match="imatch.*'x'"):
        mvt.imatch(im, im, 20.5, 20, 3, 1)
    with pytest.raises(ValueError, match="imatch.*2-D"):
        mvt.imatch(np.zeros((5, 5, 3)), im, 2, 2, 1, 1)
    bad = im.copy()
    bad[21, 22] = np.nan
    with pytest.raises(ValueError, match="imatch.*NaN"):
        mvt.imatch(im, bad, 20, 20, 3, 2)
    assert mvt.imatch(im, bad, 20, 10, 3, 2).xm[2] <= 1  # NaN outside the windows: fine


def _direct(k, t, tss, region, ny, nx):
    out = np.full((ny, nx), np.nan)
    k.zncc_search(np.ascontiguousarray(t), tss, region, out)
    return out


def _fft(k, t, tss, region, ny, nx):
    from mvt.matching.similarity import _zncc_search_fft

    out = np.full((ny, nx), np.nan)
    _zncc_search_fft(k, t, tss, region, out)
    return out


def _normalise(k, num, j0, tss, region, tsize):
    out = np.full((region.shape[0] - tsize + 1, region.shape[1] - tsize + 1), np.nan)
    k.zncc_normalise(num, np.int64(j0), tss, region, np.int64(tsize), np.int64(tsize), out)
    return out


def test_kernel_backends_identical(backend):
    rng = np.random.default_rng(2)
    t = rng.random((5, 7))
    t -= t.mean()
    region = rng.random((5 + 8, 7 + 6)) * 255
    a = _direct(load("_match", backend), t, float((t * t).sum()), region, 9, 7)
    b = _direct(load("_match", "python"), t, float((t * t).sum()), region, 9, 7)
    assert np.array_equal(a, b)
    assert a[3, 4] == pytest.approx(_zncc_def(t, region[3:8, 4:11]), abs=1e-12)


def test_subpixel():
    x, y = np.meshgrid(np.arange(9.0), np.arange(7.0))
    for px, py in ((4.3, 2.8), (3.6, 3.5), (1.2, 5.4)):
        surf = -2 * (x - px) ** 2 - 0.5 * (y - py) ** 2 + 10
        ix, iy = int(round(px)), int(round(py - 1e-9))
        ddx, ddy = mvt.subpixel(surf, ix, iy)
        assert (ix + ddx, iy + ddy) == pytest.approx((px, py), abs=1e-12)
    # the default peak: the largest element (here (4, 3))
    surf = -2 * (x - 4.3) ** 2 - 0.5 * (y - 2.8) ** 2
    assert tuple(mvt.subpixel(surf)) == pytest.approx((0.3, -0.2), abs=1e-12)
    assert mvt.subpixel(surf).ddx == pytest.approx(0.3)
    # the second-to-last column is interpolated (Release 2's range check excluded it)
    surf = -((x - 7.2) ** 2) - (y - 3) ** 2
    assert mvt.subpixel(surf, 7, 3).ddx == pytest.approx(0.2)
    # a peak on the outermost column: no neighbour on one side, offsets 0
    assert mvt.subpixel(surf, 8, 3) == (0.0, 0.0)
    # not a peak (a slope): the offset exceeds 1 and both are reset
    ramp = x * 3.0 + y * 0.1 + (x - 4) ** 2 * 0.1
    assert mvt.subpixel(ramp, 4, 3) == (0.0, 0.0)
    # flat: zero curvature, offset 0
    assert mvt.subpixel(np.ones((5, 5)), 2, 2) == (0.0, 0.0)
    # a minimum via -surf
    bowl = (x - 4.25) ** 2 + (y - 3) ** 2
    assert mvt.subpixel(-bowl, 4, 3).ddx == pytest.approx(0.25)


def test_subpixel_errors():
    with pytest.raises(ValueError, match="subpixel.*dx"):
        mvt.subpixel(np.zeros((5, 5)), 5, 2)
    with pytest.raises(TypeError, match="subpixel.*both"):
        mvt.subpixel(np.zeros((5, 5)), 2)
    with pytest.raises(ValueError, match="subpixel.*2-D"):
        mvt.subpixel(np.zeros(5))


def test_imatch_fft_path_agrees_with_direct(backend):
    from mvt.matching.similarity import _direct_is_quicker

    rng = np.random.default_rng(9)
    im = rng.random((200, 200)) * 255
    t = im[80:111, 70:101].copy()
    t -= t.mean()
    region = np.ascontiguousarray(im[40:160, 30:150])
    ny, nx = 120 - 30, 120 - 30
    assert not _direct_is_quicker(ny, region.shape[1], t.size)  # a search this large: FFT
    k = load("_match", backend)
    tss = float((t * t).sum())
    direct = _direct(k, t, tss, region, ny, nx)
    fft = _fft(k, t, tss, region, ny, nx)
    np.testing.assert_allclose(fft, direct, atol=1e-12)
    # both backends normalise identically, reading the correlations from column j0 on
    num = rng.random((ny, nx + 40))
    assert np.array_equal(_normalise(k, num, 30, tss, region, 31),
                          _normalise(load("_match", "python"), num, 30, tss, region, 31))
    assert np.array_equal(_normalise(k, num, 30, tss, region, 31),
                          _normalise(k, np.ascontiguousarray(num[:, 30:30 + nx]), 0, tss, region,
                                     31))
    # and through imatch: a large search recovers the shift
    shifted = np.roll(im, (-9, 14), axis=(0, 1))
    xm, s = mvt.imatch(im, shifted, 100, 100, 15, 40)
    assert xm[:2].tolist() == [14, -9] and s.shape == (81, 81)
    assert xm[2] == pytest.approx(1.0, abs=1e-9)


def test_imatch_fft_path_against_definition_with_a_large_mean():
    from mvt.matching.similarity import _direct_is_quicker

    # float data far from zero: the window sums swept down the region must not drift
    rng = np.random.default_rng(4)
    im = rng.random((160, 170)) * 3 + 1000.0
    im2 = np.roll(im, (5, -7), axis=(0, 1))
    x, y, w2, srch = 80, 75, 12, [-30, 33, -28, 29]
    xm, s = mvt.imatch(im, im2, x, y, w2, srch)
    assert not _direct_is_quicker(s.shape[0], s.shape[1] + 2 * w2, (2 * w2 + 1) ** 2)  # FFT
    t = im[y - w2:y + w2 + 1, x - w2:x + w2 + 1]
    for i, dy in enumerate(range(-28, 30)):
        for j, dx in list(enumerate(range(-30, 34)))[i % 5::5]:
            q = im2[y + dy - w2:y + dy + w2 + 1, x + dx - w2:x + dx + w2 + 1]
            assert s[i, j] == pytest.approx(_zncc_def(t, q), abs=1e-9)
    np.testing.assert_allclose(xm, [-7, 5, 1], atol=1e-9)


@pytest.mark.parametrize("th,ny,nx", [(31, 65, 65), (1, 600, 1), (41, 1, 300), (11, 200, 2),
                                       (7, 3, 700), (61, 40, 50)])
def test_imatch_fft_of_every_shape_agrees_with_direct(th, ny, nx):
    # a single row or column of offsets, a template as tall as the region, non-square regions
    rng = np.random.default_rng(th + ny)
    region = np.ascontiguousarray(rng.integers(0, 256, (th + ny - 1, th + nx - 1)) * 1.0)
    region[:, : min(nx, 5)] = 7.0  # constant columns: flat windows where the template is 1 wide
    t = rng.random((th, th)) * 100
    t -= t.mean()
    tss = float((t * t).sum())
    k = load("_match")
    direct = _direct(k, t, tss, region, ny, nx)
    got = _fft(k, t, tss, region, ny, nx)
    np.testing.assert_allclose(got, direct, atol=1e-11)


@pytest.mark.parametrize("th,ny,nx", [(31, 65, 65), (31, 81, 81), (41, 121, 121), (1, 600, 1),
                                       (41, 1, 300), (11, 200, 2), (61, 40, 50)])
def test_imatch_fft_binding_and_public_scipy_fft_identical(th, ny, nx):
    # the FFT path calls scipy's private pocketfft binding where it is found (see
    # _pocketfft_binding) and scipy.fft's public functions otherwise: the same bits
    from mvt.matching.similarity import _correlations_fft, _pocketfft_binding

    pp = _pocketfft_binding()
    if pp is None:  # a private API: a scipy without it (or changed) takes the public path
        pytest.skip("this scipy's pocketfft binding is missing or differs: nothing to compare")
    rng = np.random.default_rng(th * ny + nx)
    region = np.ascontiguousarray(rng.random((th + ny - 1, th + nx - 1)) * 255)
    t = rng.random((th, th)) * 100
    t -= t.mean()
    binding, public = _correlations_fft(t, region, pp), _correlations_fft(t, region)
    assert binding.shape == public.shape and np.array_equal(binding, public)
    # and they are the correlations: the valid columns against the direct sums
    got = binding[:, th - 1:th - 1 + nx]
    i, j = rng.integers(0, ny, 5), rng.integers(0, nx, 5)
    want = [np.sum(t * region[a:a + th, b:b + th]) for a, b in zip(i, j, strict=True)]
    np.testing.assert_allclose(got[i, j], want, rtol=1e-10, atol=1e-8 * np.abs(t).sum())


def test_imatch_without_the_binding_gives_the_same_scores(monkeypatch):
    from mvt.matching import similarity

    rng = np.random.default_rng(5)
    im = rng.random((200, 200)) * 255
    shifted = np.roll(im, (3, -4), axis=(0, 1))
    with_binding = mvt.imatch(im, shifted, 100, 100, 15, 32)
    monkeypatch.setattr(similarity, "_POCKETFFT", None)  # as where it is missing
    without = mvt.imatch(im, shifted, 100, 100, 15, 32)
    assert np.array_equal(with_binding.s, without.s)
    assert with_binding.xm.tolist() == without.xm.tolist() == [-4, 3, pytest.approx(1, abs=1e-9)]


def test_imatch_fft_arrays_kept_between_calls_give_fresh_results():
    # the FFT path keeps its arrays for the thread's next call of the same layout: calls of
    # other layouts in between (another template width over the same region, another
    # region), a failed call, and other threads must not leave anything in them
    from concurrent.futures import ThreadPoolExecutor

    from mvt.matching import similarity

    rng = np.random.default_rng(21)
    region = np.ascontiguousarray(rng.random((95, 95)) * 255)
    k = load("_match")

    def scores(th, tw, reg=region):
        t = rng.random((th, tw)) * 50
        t -= t.mean()
        tss = float((t * t).sum())
        ny, nx = reg.shape[0] - th + 1, reg.shape[1] - tw + 1
        return _fft(k, t, tss, reg, ny, nx), _direct(k, t, tss, reg, ny, nx)

    for th, tw in [(31, 31), (31, 9), (31, 31), (5, 31), (31, 31)]:
        fft, direct = scores(th, tw)
        np.testing.assert_allclose(fft, direct, atol=1e-11)
    im = rng.random((300, 300)) * 255
    bad = im.copy()
    bad[150, 150] = np.nan
    want = [mvt.imatch(im, np.roll(im, (i, -i), axis=(0, 1)), 150, 150, 15, 32) for i in range(4)]
    with pytest.raises(ValueError, match="NaN"):
        mvt.imatch(im, bad, 150, 150, 15, 32)  # fails after its region went into the arrays
    assert similarity._KEEP.arrays[0] == (95, 95, 31, 31)
    with ThreadPoolExecutor(2) as pool:
        got = list(pool.map(lambda i: mvt.imatch(im, np.roll(im, (i, -i), axis=(0, 1)), 150, 150,
                                                 15, 32 + (i % 2) * 8) if i < 4 else None,
                            [0, 1, 2, 3] * 5))
    for i, r in enumerate(got):
        if i % 4 % 2 == 0:
            assert np.array_equal(r.s, want[i % 4].s) and r.xm.tolist() == want[i % 4].xm.tolist()
        else:  # search 40: its own layout; the same best offset as search 32
            assert r.s.shape == (81, 81) and r.xm[:2].tolist() == want[i % 4].xm[:2].tolist()
    again = [mvt.imatch(im, np.roll(im, (i, -i), axis=(0, 1)), 150, 150, 15, 32) for i in range(4)]
    assert all(np.array_equal(a.s, w.s) for a, w in zip(again, want, strict=True))


def test_zncc_normalise_clips_to_the_unit_interval(backend):
    # rounding can carry a score just past +-1; the kernel clips, on every backend
    k = load("_match", backend)
    region = np.ascontiguousarray(np.arange(36.0).reshape(6, 6) ** 1.5)
    num = np.array([[1e9, -1e9], [0.0, 1e-3]])
    s = _normalise(k, num, 0, 10.0, region, 5)
    assert s[0, 0] == 1.0 and s[0, 1] == -1.0 and s[1, 0] == 0.0 and 0.0 < s[1, 1] < 1.0
