"""Two-view geometry against OpenCV: homography vs findHomography (exact data, noisy data and
RANSAC with 20 % outliers), homtrans vs perspectiveTransform, fmatrix vs findFundamentalMat
(8-point, up to scale), epidist vs computeCorrespondEpilines, invhomog vs decomposeHomographyMat."""

from __future__ import annotations

import numpy as np

import mvt
from mvt.validation.harness import check, compare


def _homtest():
    C = mvt.camcalp(mvt.pulnix())
    points = [[0, 0.3, 0], [-1, -1, 0], [-1, 1, 0], [1, -1, 0], [1, 1, 0]]
    uv0 = mvt.camera(C, points, mvt.transl(0, 0, 8))
    uvf = mvt.camera(C, points, mvt.transl(0, 0, 8), mvt.transl(2, 1, 0) @ mvt.trotx(0.5))
    return uv0, uvf


def _random_h(rng):
    H = np.eye(3) + rng.normal(0, 0.1, (3, 3))
    H[2, :2] = rng.normal(0, 2e-4, 2)
    H[:2, 2] = rng.normal(0, 20, 2)
    return H / H[2, 2]


def _unit(M):
    M = M / np.linalg.norm(M)
    return M * np.sign(M.flat[np.argmax(np.abs(M))])


@check
def homography_vs_findHomography():
    import cv2

    uv0, uvf = _homtest()
    Hc = cv2.findHomography(uv0, uvf, 0)[0]
    for how in ("lsq", "svd", "pinv", "eig"):
        H = mvt.homography(uv0, uvf, how)
        # exact data: OpenCV's Levenberg-Marquardt refinement stops early (its back-substitution
        # error is 2e-5 px here, mvt's 2e-13 px), hence a 1e-6 relative tolerance
        yield compare(f"homography '{how}'", "cv2.findHomography(method=0)",
                      "manual homtest (5 exact points)", H, Hc / Hc[2, 2], tolerance=1e-6,
                      relative=True)
    rng = np.random.default_rng(4)
    H0 = _random_h(rng)
    P = rng.uniform(0, 640, (60, 2))
    Q = mvt.homtrans(H0, P) + rng.normal(0, 0.5, (60, 2))
    Hc = cv2.findHomography(P, Q, 0)[0]
    grid = np.stack(np.meshgrid(np.linspace(0, 640, 9), np.linspace(0, 640, 9)), -1).reshape(-1, 2)
    for how in ("lsq", "eig"):
        H = mvt.homography(P, Q, how)
        # OpenCV refines the linear estimate by Levenberg-Marquardt on the transfer error, mvt
        # stops at the conditioned linear solution: with 0.5 px noise the two mappings differ by
        # a small fraction of the noise
        yield compare(f"homography '{how}' mapping", "cv2.findHomography(method=0) mapping",
                      "60 points, 0.5 px noise, 9x9 grid over the image (pixels)",
                      mvt.homtrans(H, grid), mvt.homtrans(Hc, grid), tolerance=0.1)


@check
def homography_ransac_vs_findHomography():
    import cv2

    rng = np.random.default_rng(7)
    H0 = _random_h(rng)
    n = 100
    P = rng.uniform(0, 640, (n, 2))
    Q = mvt.homtrans(H0, P) + rng.normal(0, 0.2, (n, 2))
    bad = rng.permutation(n)[:20]
    Q[bad] += rng.uniform(30, 100, (20, 2)) * rng.choice([-1, 1], (20, 2))
    H, inl = mvt.homography(P, Q, "ransac", 1000, 1.5, "lsq", rng=0)
    Hc, mask = cv2.findHomography(P, Q, cv2.RANSAC, 1.5)
    name = "100 points, 0.2 px noise, 20 % outliers, thresh 1.5 px"
    yield compare("homography 'ransac' inliers", "cv2.findHomography(RANSAC) mask", name,
                  inl, mask.ravel().astype(bool), tolerance=0)
    grid = np.stack(np.meshgrid(np.linspace(0, 640, 9), np.linspace(0, 640, 9)), -1).reshape(-1, 2)
    # both fit the same 80 inliers; OpenCV adds LM refinement: the mappings agree well below noise
    yield compare("homography 'ransac' mapping", "cv2.findHomography(RANSAC) mapping",
                  name + ", 9x9 grid (pixels)", mvt.homtrans(H, grid), mvt.homtrans(Hc, grid),
                  tolerance=0.1)


@check
def homtrans_vs_perspectiveTransform():
    import cv2

    rng = np.random.default_rng(2)
    H = _random_h(rng)
    p = rng.uniform(-500, 500, (200, 2))
    ref = cv2.perspectiveTransform(p[None], H)[0]
    yield compare("homtrans", "cv2.perspectiveTransform", "200 random points", mvt.homtrans(H, p),
                  ref, tolerance=1e-9, relative=True)


def _fmtest(n, seed, noise=0.0):
    rng = np.random.default_rng(seed)
    points = rng.random((n, 3))
    C = mvt.camcalp(mvt.pulnix())
    uv0 = mvt.camera(C, points, mvt.transl(0, 0, 4))
    uvf = mvt.camera(C, points, mvt.transl(0, 0, 4), mvt.transl(1, 1, 0) @ mvt.trotx(0.5))
    return uv0 + rng.normal(0, noise, uv0.shape), uvf + rng.normal(0, noise, uvf.shape)


@check
def fmatrix_vs_findFundamentalMat():
    import cv2

    for noise in (0.0, 0.5):
        uv0, uvf = _fmtest(30, 3, noise)
        Fc = cv2.findFundamentalMat(uv0, uvf, cv2.FM_8POINT)[0]
        name = f"fmtest set-up, 30 points, {noise} px noise (unit-norm F)"
        hows = ("lsq", "svd", "pinv", "eig") if noise == 0 else ("eig",)
        for how in hows:
            F = mvt.fmatrix(uv0, uvf, how)
            # OpenCV's 8-point is the normalised eigenvector method with rank-2 SVD projection:
            # the same algorithm as 'eig', so even with noise they agree to rounding
            yield compare(f"fmatrix '{how}'", "cv2.findFundamentalMat(FM_8POINT)", name,
                          _unit(F), _unit(Fc), tolerance=1e-7)
    uv0, uvf = _fmtest(30, 3, 0.5)
    F = mvt.fmatrix(uv0, uvf, "lsq")
    Fc = cv2.findFundamentalMat(uv0, uvf, cv2.FM_8POINT)[0]
    d = np.abs(np.diag(mvt.epidist(F, uv0, uvf)))
    dc = np.abs(np.diag(mvt.epidist(Fc, uv0, uvf)))
    # 'lsq' fixes one element to 1 instead of |F| = 1: a different least-squares problem, so with
    # noise the matrices differ slightly; their epipolar residuals are compared instead (pixels)
    yield compare("fmatrix 'lsq' residual", "cv2.findFundamentalMat(FM_8POINT) residual",
                  "fmtest set-up, 30 points, 0.5 px noise, RMS distance (pixels)",
                  np.sqrt(np.mean(d ** 2)), np.sqrt(np.mean(dc ** 2)), tolerance=0.05)


@check
def epidist_vs_computeCorrespondEpilines():
    import cv2

    uv0, uvf = _fmtest(15, 5, 0.3)
    F = mvt.fmatrix(uv0, uvf)
    lines = cv2.computeCorrespondEpilines(uv0.reshape(-1, 1, 2), 1, F).reshape(-1, 3)
    ref = lines @ np.column_stack([uvf, np.ones(len(uvf))]).T  # lines have a^2 + b^2 = 1
    yield compare("epidist", "cv2.computeCorrespondEpilines (signed distances)",
                  "fmtest set-up, 15 x 15 point-line pairs (pixels)", mvt.epidist(F, uv0, uvf),
                  ref, tolerance=1e-9)


@check
def invhomog_vs_decomposeHomographyMat():
    import cv2

    rng = np.random.default_rng(6)
    cases = []
    for i in range(3):
        R = (mvt.trotx(rng.normal(0, 0.3)) @ mvt.troty(rng.normal(0, 0.3)))[:3, :3]
        t = rng.normal(0, 0.4, 3)
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        cases.append((f"random motion {i + 1}, 3 distinct singular values",
                      R + np.outer(t, n) / rng.uniform(1, 4)))
    n = np.array([0.0, 0, 1])
    cases.append(("translation along the normal (2 equal singular values)",
                  np.eye(3) + np.outer(0.3 * n, n) / 2))
    for name, H in cases:
        s = mvt.invhomog(H)
        pos = s[s.d > 0]  # OpenCV reports the solutions with the plane in front, t scaled by 1/d
        ours = sorted(np.concatenate([r.R.ravel(), r.t / r.d, r.n]).round(9).tolist()
                      for r in pos)
        _, Rs, Ts, Ns = cv2.decomposeHomographyMat(H, np.eye(3))
        theirs = sorted(np.concatenate([Rs[k].ravel(), Ts[k].ravel(), Ns[k].ravel()]).round(9)
                        .tolist() for k in range(len(Rs)))
        if len(ours) != len(theirs):
            # OpenCV may repeat a solution when singular values coincide: compare as sets
            theirs = [list(x) for x in {tuple(np.round(t, 7)) for t in theirs}]
            ours = [list(x) for x in {tuple(np.round(o, 7)) for o in ours}]
            ours.sort()
            theirs.sort()
        yield compare("invhomog (R, t/d, n) with d > 0", "cv2.decomposeHomographyMat(H, I)",
                      name, np.array(ours), np.array(theirs), tolerance=1e-6)
    R = (mvt.trotx(0.2) @ mvt.troty(-0.1))[:3, :3]
    s = mvt.invhomog(2 * R)
    _, Rs, Ts, _ = cv2.decomposeHomographyMat(2 * R, np.eye(3))
    yield compare("invhomog R, t", "cv2.decomposeHomographyMat(H, I)",
                  "pure rotation (3 equal singular values)", np.r_[s[0].R.ravel(), s[0].t],
                  np.r_[Rs[0].ravel(), Ts[0].ravel()], tolerance=1e-9,
                  detail="OpenCV returns n = 0 for the undetermined plane, mvt NaN")


@check
def epiline_vs_computeCorrespondEpilines():
    import cv2
    from matplotlib.figure import Figure

    uv0, uvf = _fmtest(12, 8, 0.3)
    F = mvt.fmatrix(uv0, uvf)
    ax = Figure().add_subplot()
    ax.set_xlim(0, 640)
    ax.set_ylim(480, 0)
    drawn = mvt.epiline(F, uv0, ax=ax)
    lines = cv2.computeCorrespondEpilines(uv0.reshape(-1, 1, 2), 1, F).reshape(-1, 3)
    # every drawn line's end points lie on OpenCV's line (a^2 + b^2 = 1, so a x + b y + c is
    # the distance in pixels); double precision on both sides
    dist = [lines[k] @ np.vstack([h.get_xdata(), h.get_ydata(), np.ones(2)])
            for k, h in enumerate(drawn)]
    yield compare("epiline", "cv2.computeCorrespondEpilines (end points' distance, pixels)",
                  "fmtest set-up, 12 points, axes 640x480", np.array(dist),
                  np.zeros((len(uv0), 2)), tolerance=1e-9)
    # the lines span the axes: each end point is on the axes' border (x in {0, 640} or
    # y in {0, 480}); the error is an end point's distance from the nearest border, pixels
    ends = np.array([[(x, y) for x, y in zip(h.get_xdata(), h.get_ydata(), strict=True)]
                     for h in drawn]).reshape(-1, 2)
    off = np.minimum(np.minimum(np.abs(ends[:, 0]), np.abs(ends[:, 0] - 640)),
                     np.minimum(np.abs(ends[:, 1]), np.abs(ends[:, 1] - 480)))
    yield compare("epiline", "the border of the axes (0..640, 0..480)",
                  "fmtest set-up, 12 lines: end points' distance from the border", off,
                  np.zeros_like(off), tolerance=1e-9)


@check
def frefine_vs_findFundamentalMat():
    import cv2

    # exact correspondences: the true F is the unique zero of the Sampson cost, so frefine
    # started from a perturbed F must return OpenCV's 8-point F (to the solver's tolerance)
    uv0, uvf = _fmtest(30, 9, 0.0)
    Fc = cv2.findFundamentalMat(uv0, uvf, cv2.FM_8POINT)[0]
    rng = np.random.default_rng(2)
    F0 = _unit(Fc) + rng.normal(0, 1e-3, (3, 3))
    Fr = mvt.frefine(F0, uv0, uvf)
    yield compare("frefine", "cv2.findFundamentalMat(FM_8POINT) on exact data",
                  "fmtest set-up, 30 points, start perturbed by 1e-3 (unit-norm F)",
                  _unit(Fr), _unit(Fc), tolerance=1e-6)
    # noisy data: frefine minimises the Sampson distance (computed here from its definition,
    # Hartley & Zisserman eq. 11.9), so its cost is no larger than that of OpenCV's algebraic
    # 8-point estimate; the row's error is the excess, if any, in pixels RMS
    uv0, uvf = _fmtest(30, 9, 0.5)
    Fc = cv2.findFundamentalMat(uv0, uvf, cv2.FM_8POINT)[0]
    Fr = mvt.frefine(mvt.fmatrix(uv0, uvf), uv0, uvf)
    h0 = np.column_stack([uv0, np.ones(len(uv0))])
    hf = np.column_stack([uvf, np.ones(len(uvf))])

    def sampson_rms(F):
        Fx, Ftx = h0 @ F.T, hf @ F
        e = np.sum(hf * Fx, axis=1)
        return float(np.sqrt(np.mean(e ** 2 / (Fx[:, 0] ** 2 + Fx[:, 1] ** 2 + Ftx[:, 0] ** 2
                                               + Ftx[:, 1] ** 2))))

    yield compare("frefine", "cv2.findFundamentalMat(FM_8POINT), Sampson distance",
                  "fmtest set-up, 30 points, 0.5 px noise (excess RMS, pixels)",
                  max(sampson_rms(Fr) - sampson_rms(Fc), 0.0), 0.0, tolerance=0.0,
                  detail=f"RMS Sampson distance {sampson_rms(Fr):.4f} px (frefine), "
                         f"{sampson_rms(Fc):.4f} px (OpenCV)")
