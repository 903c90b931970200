"""Harris corner strength (iharris) against scikit-image and OpenCV."""

from __future__ import annotations

import numpy as np

import mvt
from mvt.data import path as data_path
from mvt.validation.harness import check, compare, no_equivalent

# Sobel as an x-derivative kernel, as skimage (ndi.sobel) and OpenCV (ksize=3) use
_SOBEL = np.array([[1, 0, -1], [2, 0, -2], [1, 0, -1]], float)


def _images():
    yield "camera.pgm", mvt.loadpgm(data_path("camera.pgm")).astype(float)
    yield "coins.pgm", mvt.loadpgm(data_path("coins.pgm")).astype(float)
    rng = np.random.default_rng(11)
    yield "random 100x140", rng.random((100, 140)) * 255


@check
def iharris_vs_cv2_cornerHarris():
    import cv2

    for name, im in _images():
        # no smoothing on either side (sigma 0, blockSize 1): the same Sobel derivatives and k.
        # OpenCV scales the 3x3 Sobel by 1/4, so its strength is ours / 4**4; it replicates
        # the border by reflection, so the 2-pixel frame is left out. float32 in OpenCV:
        # tolerance 1e-5 relative to the largest |C|.
        C = mvt.iharris(im, raw=True, deriv=_SOBEL, sigma=0, k=0.04).rawC / 256
        R = cv2.cornerHarris(im.astype(np.float32), 1, 3, 0.04).astype(float)
        inner = (slice(2, -2), slice(2, -2))
        yield compare("iharris", "cv2.cornerHarris(blockSize=1, ksize=3)",
                      f"{name}, sigma=0, Sobel deriv (interior)", C[inner], R[inner], 1e-5,
                      relative=True)


@check
def iharris_vs_skimage_corner_harris():
    import skimage.feature

    for name, im in _images():
        for sigma in (1.0, 2.0):
            C = mvt.iharris(im, raw=True, deriv=_SOBEL, sigma=sigma, k=0.04).rawC
            R = skimage.feature.corner_harris(im, method="k", k=0.04, sigma=sigma)
            yield compare(
                "iharris", "skimage.feature.corner_harris(method='k')",
                f"{name}, sigma={sigma}, Sobel deriv", C, R, 0.10, relative=True,
                intended_difference="the smoothing Gaussian is kgauss(sigma), truncated at "
                "ceil(2 sigma) as Release 2 (CONVENTIONS 1.4); skimage truncates at 4 sigma. "
                "Measured 2-8 % of the largest |C|; tolerance 10 %")
        # and exactly, once the truncation is matched: skimage's formula (det - k tr^2 of the
        # Sobel structure tensor) with the products smoothed by scipy with kgauss(1)
        from scipy.ndimage import convolve

        ix = convolve(im, _SOBEL, mode="constant")
        iy = convolve(im, _SOBEL.T, mode="constant")
        g = mvt.kgauss(1.0)
        a, b, c = (convolve(v, g, mode="constant") for v in (ix * ix, iy * iy, ix * iy))
        ref = a * b - c * c - 0.04 * (a + b) ** 2
        C = mvt.iharris(im, raw=True, deriv=_SOBEL, sigma=1.0, k=0.04).rawC
        yield compare("iharris", "corner_harris formula, scipy.ndimage smoothing by kgauss(1)",
                      f"{name}, sigma=1, Sobel deriv", C, ref, 1e-12, relative=True)


@check
def harris_corners_vs_skimage_corner_peaks():
    import skimage.feature

    im = mvt.loadpgm(data_path("camera.pgm")).astype(float)
    F = mvt.iharris(im, raw=True, deriv=_SOBEL, sigma=1.0, k=0.04, distance=0, edgegap=2)
    C = F.rawC
    # the same strength image given to skimage's peak picker (3x3 maxima, 1 % threshold): the
    # strongest 50 corners agree. skimage keeps plateaus (non-strict maxima) that iharris drops,
    # so the comparison is on corners whose 8 neighbours are all strictly smaller.
    pk = skimage.feature.corner_peaks(C, min_distance=1, threshold_rel=0.01, exclude_border=2)
    strict = [tuple(p) for p in pk
              if np.sum(C[p[0] - 1:p[0] + 2, p[1] - 1:p[1] + 2] >= C[p[0], p[1]]) == 1]
    strict.sort(key=lambda p: -C[p])
    ours = list(zip(F.F.y[:50].tolist(), F.F.x[:50].tolist(), strict=True))
    missing = len(set(ours) ^ {(int(r), int(c)) for r, c in strict[:50]})
    yield compare("iharris", "skimage.feature.corner_peaks on the same strength",
                  "camera.pgm, 50 strongest corners", missing, 0, 0,
                  detail="number of corners in one list but not the other")


# ---------------------------------------------------------------------------------------------
# ihist, polygon moments, max2d, and the names with no equivalent


_FLOAT_INPUT = "camera.pgm smoothed (scipy, sigma 2) + noise, float64"


@check
def ihist_vs_numpy_and_cv2_calcHist():
    import cv2

    cam = mvt.loadpgm(data_path("camera.pgm"))
    rgb = mvt.loadppm(data_path("astronaut.ppm"))
    # uint8, 256 bins: one bin per value. Counts are integers: tolerance 0.
    h = mvt.ihist(cam)
    ref = cv2.calcHist([cam], [0], None, [256], [0, 256]).ravel()
    yield compare("ihist", "cv2.calcHist(256 bins over [0, 256))", "camera.pgm uint8",
                  h.counts, ref, tolerance=0)
    yield compare("ihist", "np.histogram(bins=256, range=(0, 256))", "camera.pgm uint8",
                  h.counts, np.histogram(cam, 256, (0, 256))[0], tolerance=0)
    hc = mvt.ihist(rgb)
    refc = np.column_stack([cv2.calcHist([rgb], [k], None, [256], [0, 256]).ravel()
                            for k in range(3)])
    yield compare("ihist", "cv2.calcHist per plane", "astronaut.ppm uint8 RGB", hc.counts,
                  refc, tolerance=0)
    # float image, default range [min, max], last bin closed: numpy's own rule
    from scipy.ndimage import gaussian_filter

    rng = np.random.default_rng(3)
    f = gaussian_filter(cam.astype(float), 2) + rng.normal(0, 3, cam.shape)
    for nbins in (10, 256, 1000):
        hf = mvt.ihist(f, nbins=nbins)
        counts, edges = np.histogram(f, nbins)
        yield compare("ihist", f"np.histogram(bins={nbins})", _FLOAT_INPUT, hf.counts, counts,
                      tolerance=0)
        # bin centres: the same arithmetic up to rounding, 1e-12 of the range
        yield compare("ihist bins", f"np.histogram(bins={nbins}) edge midpoints",
                      _FLOAT_INPUT, hf.bins, (edges[:-1] + edges[1:]) / 2, tolerance=1e-12,
                      relative=True)
    u16 = rng.integers(0, 65536, (200, 300)).astype(np.uint16)
    yield compare("ihist", "cv2.calcHist(256 bins over [0, 65536))", "random uint16 200x300",
                  mvt.ihist(u16).counts,
                  cv2.calcHist([u16], [0], None, [256], [0, 65536]).ravel(), tolerance=0)


def _polygons():
    yield "4x2 rectangle at (10, 20)", np.array([[10, 20], [14, 20], [14, 22], [10, 22]], float)
    t = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    yield "40-gon ellipse, a=30 b=12 at (100, 80)", np.column_stack(
        [100 + 30 * np.cos(t), 80 + 12 * np.sin(t)])
    # a non-convex polygon (a star), and the same one in the other direction
    r = np.where(np.arange(10) % 2 == 0, 50.0, 20.0)
    s = np.linspace(0, 2 * np.pi, 10, endpoint=False) + 0.3
    star = np.column_stack([200 + r * np.cos(s), 150 + r * np.sin(s)])
    yield "10-vertex star", star
    yield "10-vertex star, reversed", star[::-1]


_RAW = ((0, 0), (1, 0), (0, 1), (2, 0), (0, 2), (1, 1), (3, 0), (2, 1), (1, 2), (0, 3))
_CENTRAL = _RAW[3:]


@check
def polygon_moments_vs_cv2_moments():
    import cv2

    for name, v in _polygons():
        # OpenCV's contour moments are Green's theorem too, in double precision on float32
        # vertices: the vertices are rounded to float32 for both sides, so only the order of
        # the sums differs. Each moment is divided by the size of its reference (for central
        # moments by that of the raw moment of the same order, from which they cancel), so
        # the error is relative per moment: 1e-12.
        v32 = v.astype(np.float32)
        m = cv2.moments(v32.reshape(-1, 1, 2))
        vv = v32.astype(float)
        raw = np.array([m[f"m{p}{q}"] for p, q in _RAW])
        yield compare("mpq", "cv2.moments(contour) m00 .. m03", f"{name}, the 10 moments of "
                      "order <= 3, each / |reference|", [mvt.mpq(vv, p, q) for p, q in _RAW]
                      / np.abs(raw), raw / np.abs(raw), tolerance=1e-12)
        scale = np.array([max(abs(m[f"m{p}{q}"]), abs(m[f"mu{p}{q}"])) for p, q in _CENTRAL])
        mu = np.array([m[f"mu{p}{q}"] for p, q in _CENTRAL])
        yield compare("upq", "cv2.moments(contour) mu20 .. mu03", f"{name}, the 7 central "
                      "moments of order 2, 3, each / |m_pq|",
                      [mvt.upq(vv, p, q) for p, q in _CENTRAL] / scale, mu / scale,
                      tolerance=1e-12)
        # nu_pq = mu_pq / m00^((p+q)/2 + 1): scaled back by the same factor as mu_pq
        nscale = scale / np.array([m["m00"] ** ((p + q) / 2 + 1) for p, q in _CENTRAL])
        nu = np.array([m[f"nu{p}{q}"] for p, q in _CENTRAL])
        yield compare("npq", "cv2.moments(contour) nu20 .. nu03", f"{name}, the 7 normalised "
                      "central moments, each / |m_pq| / m00^((p+q)/2+1)",
                      [mvt.npq(vv, p, q) for p, q in _CENTRAL] / nscale, nu / nscale,
                      tolerance=1e-12)


@check
def max2d_vs_skimage_peak_local_max():
    from skimage.feature import peak_local_max

    rng = np.random.default_rng(17)
    cases = [("random 60x80", rng.random((60, 80)))]
    x, y = np.meshgrid(np.arange(90.0), np.arange(70.0))
    cases.append(("Gaussian blob at (41.3, 27.6) + noise",
                  np.exp(-((x - 41.3) ** 2 + (y - 27.6) ** 2) / 20) + rng.normal(0, 1e-3, x.shape)))
    hough = mvt.ihough(mvt.testpattern("squares", 128, 128, 64) > 0)
    cases.append(("Hough accumulator of a square", np.asarray(hough.h, float)))
    for name, im in cases:
        r, c = mvt.max2d(im)
        pk = peak_local_max(im, min_distance=1, num_peaks=1, exclude_border=False)[0]
        # the integer peak is the global maximum (unique here); the refinement stays inside
        # its 3x3 neighbourhood, so within 1 pixel of it (checked exactly just below)
        yield compare("max2d", "skimage.feature.peak_local_max(num_peaks=1)", name, [r, c], pk,
                      tolerance=1.0, detail="distance from the integer peak, pixels")
        # the refinement from its definition: value-weighted centroid of the 3x3 neighbourhood
        i, j = pk
        if 0 < i < im.shape[0] - 1 and 0 < j < im.shape[1] - 1:
            w = im[i - 1:i + 2, j - 1:j + 2]
            ref = [i + (w.sum(axis=1) @ [-1, 0, 1]) / w.sum(), j + (w.sum(axis=0) @ [-1, 0, 1])
                   / w.sum()]
            yield compare("max2d", "3x3 value-weighted centroid (NumPy, from the definition)",
                          name, [r, c], ref, tolerance=1e-12)


@check
def features_without_equivalent():
    yield no_equivalent(
        "markfeatures", "draws markers on matplotlib axes at the given positions",
        ["tests/test_harris.py::test_markfeatures"])
    yield no_equivalent(
        "HarrisParams", "the documented defaults of iharris's options, checked against the "
        "manual", ["tests/test_harris.py::test_defaults"])
