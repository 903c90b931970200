"""homography and fmatrix RANSAC fit and score their hypotheses in blocks (issue 27): the result,
the samples tried and the iteration RANSAC stops at must be those of the sequential algorithm,
one ``Generator.choice`` sample, one fit and one score at a time, written out here."""

from __future__ import annotations

import importlib

import numpy as np
import pytest

import mvt

# the modules (mvt.multiview's names homography and fmatrix are the functions)
hm = importlib.import_module("mvt.multiview.homography")
fm = importlib.import_module("mvt.multiview.fundamental")
_estimate = importlib.import_module("mvt.multiview._estimate")

METHODS = ["lsq", "svd", "pinv", "eig"]


def sequential_ransac(n, k, fit, errors, iterations, thresh, gen):
    """RANSAC as Fischler and Bolles, with mvt's adaptive stopping rule (99.9 % confidence of
    one outlier-free sample, ``ceil(log(1e-3) / log(1 - w^k))`` for inlier fraction ``w``), ties
    in the count broken by the smaller sum of distances, then refits on the consensus set until
    it is stable. Returns (model, inliers, iterations run)."""
    best_count, best_err, best = -1, np.inf, None
    needed, i = iterations, 0
    while i < min(iterations, needed):
        i += 1
        sample = gen.choice(n, size=k, replace=False)
        model = fit(sample)
        if model is None:
            continue
        e = errors(model)
        ok = (e <= thresh).all(axis=1)
        count, err = int(ok.sum()), float(e[ok].sum())
        if count > best_count or (count == best_count and err < best_err):
            best_count, best_err, best = count, err, ok
            w = count / n
            if w >= 1:
                needed = i
            elif w > 0 and np.log1p(-w ** k) < 0:
                needed = int(np.ceil(np.log(1e-3) / np.log1p(-w ** k)))
    if best is None or best_count < min(k + 1, n):
        return None, None, i
    inliers = best
    for _ in range(10):
        model = fit(np.flatnonzero(inliers))
        if model is None:
            break
        new = (errors(model) <= thresh).all(axis=1)
        if new.sum() < k or np.array_equal(new, inliers):
            break
        inliers = new
    model = fit(np.flatnonzero(inliers))
    return model, (errors(model) <= thresh).all(axis=1), i


def homography_reference(P, Q, iterations, thresh, how2, gen):
    def fit(idx):  # the one-sample fit: the linear estimate on those points
        try:
            return mvt.homography(P[idx], Q[idx], how2)
        except ValueError:
            return None

    def errors(H):  # the two transfer distances
        try:
            Hi = np.linalg.inv(H)
        except np.linalg.LinAlgError:
            return np.full((len(P), 2), np.inf)
        with np.errstate(divide="ignore", invalid="ignore"):
            d = np.column_stack([np.hypot(*(mvt.homtrans(H, P) - Q).T),
                                 np.hypot(*(mvt.homtrans(Hi, Q) - P).T)])
        d[np.isnan(d)] = np.inf
        return d

    return sequential_ransac(len(P), 4, fit, errors, iterations, thresh, gen)


def fmatrix_reference(P, Q, iterations, thresh, how2, gen):
    def fit(idx):
        try:
            return mvt.fmatrix(P[idx], Q[idx], how2)
        except ValueError:
            return None

    ha = np.column_stack([P, np.ones(len(P))])
    hb = np.column_stack([Q, np.ones(len(Q))])

    def errors(F):  # each point's distance from the epipolar line of the other
        la, lb = ha @ F.T, hb @ F
        num = np.abs(np.sum(hb * la, axis=1))
        with np.errstate(divide="ignore", invalid="ignore"):
            d = np.column_stack([num / np.hypot(la[:, 0], la[:, 1]),
                                 num / np.hypot(lb[:, 0], lb[:, 1])])
        return np.where(np.isnan(d), np.inf, d)

    return sequential_ransac(len(P), 8, fit, errors, iterations, thresh, gen)


def homography_set(seed, n, outliers, noise=0.3):
    rng = np.random.default_rng(seed)
    H = np.array([[0.9, -0.1, 30], [0.05, 1.1, -20], [1e-4, -2e-4, 1]])
    P = rng.uniform(0, 640, (n, 2))
    Q = mvt.homtrans(H, P) + rng.normal(0, noise, (n, 2))
    k = int(outliers * n)
    Q[:k] += rng.uniform(20, 80, (k, 2)) * rng.choice([-1, 1], (k, 2))
    return P, Q


def fmatrix_set(seed, n, outliers):
    rng = np.random.default_rng(seed)
    C = mvt.camcalp(mvt.pulnix())
    X = rng.random((n, 3))
    P = mvt.camera(C, X, mvt.transl(0, 0, 4))  # Fortran-ordered, as camera returns it
    Q = mvt.camera(C, X, mvt.transl(0, 0, 4), mvt.transl(1, 1, 0) @ mvt.trotx(0.5))
    Q = Q + rng.normal(0, 0.2, Q.shape)
    k = int(outliers * n)
    Q[:k] += rng.uniform(10, 60, (k, 2)) * rng.choice([-1, 1], (k, 2))
    return P, Q


def check_same(result, reference, gen, ref_gen):
    model, inliers, _ = reference
    if model is None:
        assert isinstance(result, str) and "consensus" in result
    else:
        np.testing.assert_array_equal(result.M, model)
        np.testing.assert_array_equal(result.inliers, inliers)
    # the same number of samples drawn: both generators are at the same place
    assert gen.bit_generator.state == ref_gen.bit_generator.state
    assert gen.random() == ref_gen.random()


def run(func, *args, **kw):
    try:
        return func(*args, **kw)
    except ValueError as exc:
        return str(exc)


@pytest.mark.parametrize("how2", METHODS)
@pytest.mark.parametrize("seed, n, outliers, iterations, thresh", [
    (0, 500, 0.3, 2000, 2.0),   # the benchmark's case
    (1, 200, 0.6, 2000, 1.5),   # many blocks before the stopping rule bites
    (2, 60, 0.1, 15, 1.0),      # the iteration limit stops it inside a block
    (3, 40, 0.5, 60, 1e-3),     # a threshold below the noise: no consensus
])
def test_homography_ransac_is_the_sequential_algorithm(how2, seed, n, outliers, iterations,
                                                        thresh):
    P, Q = homography_set(seed, n, outliers)
    gen, ref_gen = np.random.default_rng(seed + 100), np.random.default_rng(seed + 100)
    reference = homography_reference(P, Q, iterations, thresh, how2, ref_gen)
    result = run(mvt.homography, P, Q, "ransac", iterations, thresh, how2, rng=gen)
    check_same(result, reference, gen, ref_gen)
    # an int seed is the same generator
    again = run(mvt.homography, P, Q, "ransac", iterations, thresh, how2, rng=seed + 100)
    if not isinstance(result, str):
        np.testing.assert_array_equal(again.M, result.M)


def test_homography_ransac_stops_where_the_sequential_one_does():
    P, Q = homography_set(4, 300, 0.35)
    for seed in range(6):
        gen, ref_gen = np.random.default_rng(seed), np.random.default_rng(seed)
        _, _, stopped = homography_reference(P, Q, 2000, 2.0, "lsq", ref_gen)
        mvt.homography(P, Q, "ransac", 2000, 2.0, rng=gen)
        counted = np.random.default_rng(seed)
        for _ in range(stopped):
            counted.choice(len(P), size=4, replace=False)
        assert 16 < stopped < 2000  # the stopping rule, not the limit, nor the first block
        assert gen.bit_generator.state == counted.bit_generator.state


def test_homography_ransac_degenerate_samples_and_exact_data():
    # repeated and collinear points make degenerate samples; exact data makes ties in the count
    rng = np.random.default_rng(5)
    P = rng.uniform(0, 100, (40, 2))
    P[:12] = P[0]
    P[12:20, 1] = 2 * P[12:20, 0]
    H = np.array([[1.0, 0.1, 3], [0, 1, 2], [0, 0, 1]])
    Q = mvt.homtrans(H, P)
    Q[30:] += 25.0
    for seed in range(4):
        gen, ref_gen = np.random.default_rng(seed), np.random.default_rng(seed)
        reference = homography_reference(P, Q, 200, 1.0, "lsq", ref_gen)
        check_same(run(mvt.homography, P, Q, "ransac", 200, 1.0, rng=gen), reference, gen,
                   ref_gen)


@pytest.mark.parametrize("how2", METHODS)
@pytest.mark.parametrize("seed, n, outliers, iterations, thresh", [
    (0, 120, 0.25, 2000, 1.0),
    (1, 60, 0.1, 12, 0.8),
])
def test_fmatrix_ransac_is_the_sequential_algorithm(how2, seed, n, outliers, iterations,
                                                     thresh):
    P, Q = fmatrix_set(seed, n, outliers)
    gen, ref_gen = np.random.default_rng(seed + 50), np.random.default_rng(seed + 50)
    reference = fmatrix_reference(P, Q, iterations, thresh, how2, ref_gen)
    result = run(mvt.fmatrix, P, Q, "ransac", iterations, thresh, how2, rng=gen)
    check_same(result, reference, gen, ref_gen)


@pytest.mark.parametrize("n, k", [(9, 8), (12, 4), (500, 4), (500, 8), (10000, 4),
                                  (3 * 2 ** 30, 4)])
def test_draw_samples_are_generator_choice(n, k):
    # (3 * 2**30, 4): Lemire's method rejects about a quarter of the words
    for seed in range(3):
        for m in (1, 5, 37):  # replayed as Python ints, and with NumPy
            a, b = np.random.default_rng(seed), np.random.default_rng(seed)
            for _ in range(seed):  # a half word pending or not
                a.integers(0, 5)
                b.integers(0, 5)
            want = np.array([a.choice(n, size=k, replace=False) for _ in range(m)])
            np.testing.assert_array_equal(_estimate.draw_samples(b, n, k, m), want)
            assert a.bit_generator.state == b.bit_generator.state


def test_draw_samples_other_bit_generator():
    a, b = np.random.Generator(np.random.MT19937(3)), np.random.Generator(np.random.MT19937(3))
    want = np.array([a.choice(50, size=4, replace=False) for _ in range(9)])
    np.testing.assert_array_equal(_estimate.draw_samples(b, 50, 4, 9), want)
    assert a.random() == b.random()


@pytest.mark.parametrize("how", METHODS)
def test_batched_fits_have_the_bits_of_one_sample_fits(how):
    rng = np.random.default_rng(8)
    P, Q = homography_set(8, 100, 0.3)
    Pf, Qf = fmatrix_set(8, 100, 0.3)
    for degenerate in (False, True):
        if degenerate:  # repeated points: samples the one-sample fit rejects
            P[:10], Pf[:10] = P[0], Pf[0]
        for fit_batch, fit, A, B, k in ((hm._fit_batch, hm._fit, P, Q, 4),
                                        (fm._fit_batch, fm._fit, Pf, Qf, 8)):
            idx = np.array([rng.choice(100, size=k, replace=False) for _ in range(40)])
            if degenerate:
                idx[:6, :3] = [0, 1, 2]

            def one(sample, fit=fit, A=A, B=B):
                try:
                    return fit(A[sample], B[sample], how)
                except ValueError:
                    return None

            if degenerate:  # as RANSAC calls it: one by one if LAPACK fails on one of them
                models, ok = _estimate.fit_each(lambda i, f=fit_batch, A=A, B=B:
                                                f(A[i], B[i], how), one, idx)
            else:
                models, ok = fit_batch(A[idx], B[idx], how)
            for j, sample in enumerate(idx):
                expected = one(sample)
                assert ok[j] == (expected is not None)
                if expected is not None:
                    assert models[j].tobytes() == expected.tobytes()
            assert ok.sum() >= 30


def test_inlier_mask_at_the_threshold():
    # hypot decides, where the squared distance is too close to the threshold to tell
    P = np.array([[0.0, 0], [10, 0], [0, 10], [5, 5], [1, 2], [3, 1]])
    H = np.eye(3)[None]
    for shift in ([3.0, 4.0], [3.0, 4.000000001], [2.9999999, 4.0], [np.inf, 0.0]):
        for thresh in (5.0, 5.0 * (1 + 1e-12), 1e-120, 1e120):
            Q = P + np.array(shift)
            with np.errstate(invalid="ignore"):
                want = np.hypot(*(mvt.homtrans(H[0], P) - Q).T) <= thresh
                got = hm._within(P, H, Q, thresh)
            np.testing.assert_array_equal(got[0], want)


def test_collinearity_test_unchanged_near_its_threshold():
    # singular values of the centred points in ratio d: 'collinear' raised for d <= 1e-9 only
    for d, collinear in ((1e-10, True), (1e-8, False), (0.0, True)):
        P = np.array([[-1.0, -d], [1, -d], [-1, d], [1, d], [0.5, 0], [-0.5, 0]]) * 100 + 300
        Q = P * 2 + 1
        with pytest.raises(ValueError) if collinear else np.errstate():
            try:
                mvt.homography(P, Q)
            except ValueError as exc:
                assert ("collinear" in str(exc)) == collinear
                if collinear:
                    raise


def test_sample_replay_in_use():
    # the replay matches this NumPy's Generator.choice (else RANSAC draws with choice itself,
    # correct but slower): a NumPy that changes choice's algorithm shows here
    assert _estimate._replay_matches()
    gen = np.random.default_rng(0)
    assert _estimate._replay_choice(gen.bit_generator, 500, 4, 3) is not None


def test_homography_ransac_ties_in_the_count():
    # two planes of 20 points each: hypotheses of either reach the same count, and the smaller
    # sum of distances decides which consensus set is kept
    rng = np.random.default_rng(6)
    P = rng.uniform(0, 400, (40, 2))
    H1 = np.array([[1.0, 0.05, 10], [0.02, 0.95, -5], [1e-4, 0, 1]])
    H2 = np.array([[0.8, -0.1, 150], [0.1, 1.2, 60], [0, 2e-4, 1]])
    Q = np.vstack([mvt.homtrans(H1, P[:20]) + rng.normal(0, 0.3, (20, 2)),
                   mvt.homtrans(H2, P[20:]) + rng.normal(0, 0.1, (20, 2))])
    kept = set()
    for seed in range(4):
        gen, ref_gen = np.random.default_rng(seed), np.random.default_rng(seed)
        reference = homography_reference(P, Q, 500, 2.0, "lsq", ref_gen)
        result = run(mvt.homography, P, Q, "ransac", 500, 2.0, rng=gen)
        check_same(result, reference, gen, ref_gen)
        kept.add(bool(result.inliers[20:].all()))
    assert kept == {True}  # the less noisy plane wins the ties
