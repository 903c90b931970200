"""The ``_mv`` kernel (issue 27), in every backend: fmatrix's conditioning and design matrix in
one call, bit for bit the NumPy code it replaces (``_estimate.condition`` and
``fundamental._design``), and fmatrix through it bit for bit fmatrix through the checked path;
homography RANSAC's conditioning of its samples, bases, scaling and inlier masks."""

from __future__ import annotations

import importlib

import numpy as np
import pytest

import mvt
from mvt._kernels import _compiled, load

fm = importlib.import_module("mvt.multiview.fundamental")
hm = importlib.import_module("mvt.multiview.homography")
_estimate = importlib.import_module("mvt.multiview._estimate")

BACKENDS = ["python", "numpy"] + (["pythran"] if _compiled("_pnm") is not None else [])
# point counts around NumPy's pairwise-sum blocks (8 partial sums, runs of 128 halved)
SIZES = [8, 9, 15, 16, 17, 127, 128, 129, 255, 256, 257, 1000, 1031, 2050]


def _points(rng, n, order, scale):
    p = rng.normal(size=(n, 2)) * scale + rng.normal(size=2) * 100
    return np.asfortranarray(p) if order == "F" else p


def _reference(pa, pb):
    """The conditioning and the transposed design matrix as the NumPy path computes them."""
    q, ca, cb, _ = _estimate.condition(np.concatenate((pa.T, pb.T)), pa, pb)
    return np.stack([_estimate.similarity(*ca), _estimate.similarity(*cb)]), fm._design(q).T


def _kernel(backend, pa, pb):
    T = np.full((2, 3, 3), np.nan)
    At = np.full((9, len(pa)), np.nan)
    ok = load("_mv", backend).fmatrix_design(pa.ravel("K"), pa.flags.c_contiguous,
                                             pb.ravel("K"), pb.flags.c_contiguous, T, At)
    return ok, T, At


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("orders", ["CC", "CF", "FC", "FF"])
def test_fmatrix_design_is_the_numpy_conditioning_bit_for_bit(backend, orders):
    rng = np.random.default_rng(len(backend) * 7 + ord(orders[0]) + 3 * ord(orders[1]))
    sizes = SIZES if backend != "python" else SIZES[:10]
    for n in sizes:
        for scale in (1e-3, 1.0, 300.0):
            pa = _points(rng, n, orders[0], scale)
            pb = _points(rng, n, orders[1], 1.0)
            ok, T, At = _kernel(backend, pa, pb)
            T0, At0 = _reference(pa, pb)
            assert ok is True or ok == 1
            np.testing.assert_array_equal(T, T0)
            np.testing.assert_array_equal(At, At0)


@pytest.mark.parametrize("backend", BACKENDS)
def test_fmatrix_design_refuses_what_the_checked_path_must_decide(backend):
    rng = np.random.default_rng(5)
    pa, pb = rng.uniform(0, 640, (20, 2)), rng.uniform(0, 640, (20, 2))
    assert _kernel(backend, pa, pb)[0]
    for bad in (np.nan, np.inf, -np.inf):
        p = pa.copy()
        p[7, 1] = bad
        assert not _kernel(backend, p, pb)[0]
        assert not _kernel(backend, pb, np.asfortranarray(p))[0]
    line = np.column_stack([np.arange(20.0), 2.0 * np.arange(20.0) + 1])
    assert not _kernel(backend, line, pb)[0]
    assert not _kernel(backend, pa, np.full((20, 2), 3.0))[0]  # one point repeated
    assert not _kernel(backend, pa * 1e160, pb)[0]  # squares that could overflow
    assert not _kernel(backend, pa, pb * 1e-160 + 1.0)[0]  # a spread the sums lose


def _checked(pa, pb, how):
    """fmatrix by the checked path of conditioned_pair and _fit, which the kernel bypasses."""
    pa, pb, q, ca, cb = _estimate.conditioned_pair("fmatrix", pa, pb, 8)
    return fm._fit(pa, pb, how, q, ca, cb)


@pytest.mark.parametrize("how", ["eig", "lsq", "svd", "pinv"])
def test_fmatrix_through_the_kernel_is_the_checked_fit(how):
    rng = np.random.default_rng(11)
    C = mvt.camcalp(mvt.pulnix())
    for n in (8, 9, 20, 200, 1000):
        X = rng.random((n, 3))
        pa = mvt.camera(C, X, mvt.transl(0, 0, 4))  # Fortran-ordered, as camera returns
        pb = mvt.camera(C, X, mvt.transl(0, 0, 4), mvt.transl(1, 1, 0) @ mvt.trotx(0.5))
        pb = pb + rng.normal(0, 0.3, pb.shape)
        for a, b in ((pa, pb), (np.ascontiguousarray(pa), pb),
                     (pa, np.ascontiguousarray(pb))):
            assert fm._fit_usable(a, b, how) is not None  # the case under test
            np.testing.assert_array_equal(mvt.fmatrix(a, b, how), _checked(a, b, how))


def test_fmatrix_rejects_as_before_what_the_kernel_refuses():
    rng = np.random.default_rng(12)
    pa, pb = rng.uniform(0, 640, (20, 2)), rng.uniform(0, 640, (20, 2))
    p = pa.copy()
    p[3, 0] = np.nan
    with pytest.raises(ValueError, match="fmatrix: .*'Pa'.*NaN"):
        mvt.fmatrix(p, pb, "eig")
    line = np.column_stack([np.arange(20.0), 2.0 * np.arange(20.0) + 1])
    with pytest.raises(ValueError, match="fmatrix: the points of 'Pb' are all collinear"):
        mvt.fmatrix(pa, line, "eig")


def _samples(rng, n, B):
    idx = np.array([rng.choice(n, size=4, replace=False) for _ in range(B)])
    return idx


@pytest.mark.parametrize("backend", BACKENDS)
def test_homography_bases_are_the_batched_conditioning(backend):
    rng = np.random.default_rng(21)
    for scale in (1e-3, 1.0, 1e4):
        pa, pb = rng.uniform(0, 640, (50, 2)) * scale, rng.uniform(0, 640, (50, 2))
        pa[:5] = pa[0]  # repeated points: samples with a zero spread (s = 1)
        idx = _samples(rng, 50, 30)
        idx[:3] = [0, 1, 2, 3]
        B = len(idx)
        S = np.full((4 * B, 3, 3), np.nan)
        X = np.full((2 * B, 3, 4), np.nan)
        load("_mv", backend).homography_bases(pa, pb, idx, S, X)
        both = np.concatenate([pa[idx], pb[idx]])
        T = _estimate.normaliser_batch(both)
        np.testing.assert_array_equal(S[:2 * B], T)
        np.testing.assert_array_equal(X[:, :2], np.swapaxes(_estimate.apply_batch(T, both), 1, 2))
        np.testing.assert_array_equal(X[:, 2], 1.0)


@pytest.mark.parametrize("backend", BACKENDS)
def test_homography_scale_bases(backend):
    rng = np.random.default_rng(22)
    B = 6
    X = rng.normal(size=(2 * B, 3, 4))
    lam = rng.normal(size=(2 * B, 3))
    lam[1, 2] = np.nan  # singular basis of sample 1 in the first image
    lam[B + 3, 0] = 1e-12  # a nearly degenerate one of sample 3 in the second
    lam[4] = [1e5, 2e5, -3e5]  # large but within 1e10 of 1
    S = np.full((4 * B, 3, 3), np.nan)
    ok = np.ones(B, dtype=bool)
    load("_mv", backend).homography_scale_bases(X, lam, S, ok)
    np.testing.assert_array_equal(ok, [True, False, True, False, True, True])
    for j in range(2 * B):
        want = X[j, :, :3] * lam[j] if ok[j % B] else np.eye(3)
        np.testing.assert_array_equal(S[2 * B + j], want)
    assert np.isnan(S[:2 * B]).all()  # the conditionings are not touched


@pytest.mark.parametrize("backend", BACKENDS)
def test_scale_unit33_kernel(backend):
    rng = np.random.default_rng(23)
    M = rng.normal(size=(7, 3, 3))
    M[2, 2, 2] = 0.0
    M[3, 2, 2] = 1e-12
    M[4, 0, 1] = np.nan
    out = np.empty_like(M)
    other = np.zeros(7, dtype=bool)
    with np.errstate(divide="ignore", invalid="ignore"):
        load("_mv", backend).scale_unit33(M, out, other)
        np.testing.assert_array_equal(out, M / M[:, 2:3, 2:3])
    np.testing.assert_array_equal(other, [False, False, True, True, True, False, False])
    np.testing.assert_array_equal(_estimate.scale_unit33_batch(M[[0, 2, 3]]),
                                  [_estimate.scale_unit33(M[j]) for j in (0, 2, 3)])


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("thresh", [2.0, 5.0, 1e-120, 1e120])
def test_homography_within_is_hypot_of_the_transfer(backend, thresh):
    rng = np.random.default_rng(24)
    p = rng.uniform(0, 640, (300, 2))
    H = np.stack([np.eye(3) + rng.normal(0, 1e-3, (3, 3)) for _ in range(5)])
    H[:, 2, 2] = 1.0
    H[4, 2] = [1e-2, 0.0, -3.2]  # points mapped to infinity: not within
    q = np.empty_like(p)
    load("_colour").homtrans(p, np.ascontiguousarray(H[0]), q)
    d = rng.normal(size=(300, 2))
    r = thresh * rng.choice([0.5, 1.0, 1.5], 300)  # inside, at and outside the threshold
    q += d * (r / np.hypot(d[:, 0], d[:, 1]))[:, None]
    q[7] = np.inf
    lo, hi = hm._near(thresh)
    first = np.ones((5, 300), dtype=np.uint8)
    first[:, ::3] = 0
    K = load("_mv", backend)
    extreme = not 1e-100 < thresh < 1e100  # the squares would underflow or overflow
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for both in (False, True):
            want = np.empty((5, 300), dtype=bool)
            d2 = np.empty((5, 300))
            for r in range(5):
                t = np.empty_like(p)
                load("_colour").homtrans(p, np.ascontiguousarray(H[r]), t)
                u, v = (t - q).T
                want[r] = np.hypot(u, v) <= thresh
                d2[r] = u * u + v * v
            if both:
                want &= first.view(bool)
            code = first.copy()
            undecided = K.homography_within(p, q, H, lo, hi, both, code)
            # 1 / 0 where the squared distance decides, 2 where hypot must (near or NaN)
            expect = np.where(d2 <= lo, 1, np.where(d2 > hi, 0, 2))
            if both:
                expect[first == 0] = 0
            np.testing.assert_array_equal(code, expect)
            assert undecided == np.count_nonzero(expect == 2)
            assert np.all(want[code == 1]) and not np.any(want[code == 0])
            if extreme:  # the squares would underflow or overflow: hypot decides all
                assert undecided == (first.sum() if both else first.size)
            else:
                assert 0 < undecided < first.size // 2
            mask = first.copy()
            np.testing.assert_array_equal(hm._within_into(p, q, H, thresh, both, mask), want)
            assert 0 < want[0].sum() < 300


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("orders", ["CC", "FC", "CF"])
def test_homography_design_is_the_numpy_design_bit_for_bit(backend, orders):
    rng = np.random.default_rng(31 + len(backend) + ord(orders[0]))
    for n in (5, 8, 17, 130, 700):
        pa = _points(rng, n, orders[0], 50.0)
        pb = _points(rng, n, orders[1], 0.01)
        T = np.full((2, 3, 3), np.nan)
        At = np.full((9, 2 * n), np.nan)
        assert load("_mv", backend).homography_design(
            pa.ravel("K"), pa.flags.c_contiguous, pb.ravel("K"), pb.flags.c_contiguous, T,
            np.empty((4, n)), At)
        q, ca, cb, _ = _estimate.condition(np.concatenate((pa.T, pb.T)), pa, pb)
        np.testing.assert_array_equal(T[0], _estimate.similarity(*ca))
        np.testing.assert_array_equal(T[1], _estimate.similarity(*cb))
        assert At.tobytes() == np.ascontiguousarray(hm._design(q).T).tobytes()  # -0.0 too


@pytest.mark.parametrize("how", ["eig", "lsq", "svd", "pinv"])
def test_homography_through_the_kernel_is_the_checked_fit(how):
    rng = np.random.default_rng(32)
    for n in (5, 12, 300):
        H = np.eye(3) + rng.normal(0, 0.05, (3, 3))
        pa = rng.uniform(0, 640, (n, 2))
        pb = mvt.homtrans(H, pa) + rng.normal(0, 0.5, (n, 2))
        for a, b in ((pa, pb), (np.asfortranarray(pa), pb)):
            assert hm._fit_usable(a, b, how) is not None  # the case under test
            a2, b2, q, ca, cb = _estimate.conditioned_pair("homography", a, b, 4)
            want = _estimate.fit_conditioned(a2, b2, hm._design, how, "homography",
                                             "homography", q, ca, cb)
            h, Ta, Tb = want
            want = _estimate.scale_unit33(np.linalg.inv(Tb) @ h.reshape(3, 3) @ Ta)
            np.testing.assert_array_equal(mvt.homography(a, b, how), want)


@pytest.mark.parametrize("backend", BACKENDS)
def test_points_spread(backend):
    rng = np.random.default_rng(33)
    K = load("_mv", backend)
    p = rng.uniform(0, 640, (40, 2))
    for q in (p, np.asfortranarray(p)):
        assert K.points_spread(q.ravel("K"), q.flags.c_contiguous, 40)
    line = np.column_stack([np.arange(40.0), 3.0 * np.arange(40.0) - 7])
    nearly = line + np.array([0.0, 1e-9]) * (np.arange(40) % 2)[:, None]
    for q in (line, nearly, np.full((40, 2), 2.0), p * 1e101):
        assert not K.points_spread(q.ravel("K"), True, 40)
    q = p.copy()
    q[5, 0] = np.nan
    assert not K.points_spread(q.ravel("K"), True, 40)


@pytest.mark.parametrize("backend", BACKENDS)
def test_replay_choice_is_generator_choice(backend):
    rng = np.random.default_rng(34)
    K = load("_mv", backend)
    for n, k, m in ((500, 4, 40), (9, 8, 10), (37, 8, 25), (10000, 4, 64), (3, 2, 5)):
        for pending in (0, 1):
            gen = np.random.default_rng(int(rng.integers(1 << 30)))
            if pending:
                gen.integers(0, 10)  # leaves a half word
            bg = gen.bit_generator
            state = bg.state
            assert int(state["has_uint32"]) == pending
            raw = bg.random_raw(((2 * k - 1) * m - pending + 1) // 2)
            bg.state = state
            want = np.array([gen.choice(n, size=k, replace=False) for _ in range(m)])
            out = np.full((m, k), -1, dtype=np.int64)
            assert K.replay_choice(raw.view(np.uint32), int(state["uinteger"]), pending, n, k,
                                   out)
            np.testing.assert_array_equal(out, want)
            # the Python-int and NumPy replays (n >= 2**31, big-endian) give the same samples
            for replay in (_estimate._replay_few, _estimate._replay_many):
                got = replay(raw, int(state["uinteger"]), pending, n, k, m)
                np.testing.assert_array_equal(got, want)
    # a word Lemire's method rejects (low half of w·(top + 1) below 2³² mod (top + 1)): 0
    assert (0xFFFFFFFF - 496) % 497 > 0
    words = np.zeros(14, dtype=np.uint32)
    assert not K.replay_choice(words, 0, 0, 500, 4, np.empty((2, 4), dtype=np.int64))
    words[0] = 1 << 31
    assert not K.replay_choice(words, 0, 0, 500, 4, np.empty((2, 4), dtype=np.int64))
