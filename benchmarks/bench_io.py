"""Files and video: YUV to RGB conversion beside OpenCV (a kernel: 8-bit codes in integer
arithmetic, one pass over the pixels; other depths from table terms per code, in threads), and
reading a YUV4MPEG2 stream (no peer)."""

from __future__ import annotations

import io

import numpy as np
import pytest

import mvt
from benchmarks.common import bench

cv2 = pytest.importorskip("cv2")


@pytest.fixture(scope="module")
def i420():
    rgb = mvt.loadppm(mvt.data.path("astronaut.ppm"))
    rgb = np.ascontiguousarray(np.tile(rgb, (2, 2, 1)))  # 1024 x 1024
    buf = cv2.cvtColor(rgb, cv2.COLOR_RGB2YUV_I420)
    n, c = 1024 * 1024, 512 * 512
    flat = buf.ravel()
    return buf, flat[:n].reshape(1024, 1024), flat[n:n + c].reshape(512, 512), \
        flat[n + c:].reshape(512, 512)


G_RGB2 = "yuv2rgb2 1024x1024 I420 uint8"


def test_yuv2rgb2_mvt(benchmark, i420):
    _, y, u, v = i420
    bench(benchmark, G_RGB2, "mvt", mvt.yuv2rgb2, y, u, v)


def test_yuv2rgb2_mvt_1t(benchmark, i420):
    _, y, u, v = i420
    bench(benchmark, G_RGB2, "mvt-1t", mvt.yuv2rgb2, y, u, v)


def test_yuv2rgb2_cv2(benchmark, i420):
    bench(benchmark, G_RGB2, "cv2", cv2.cvtColor, i420[0], cv2.COLOR_YUV2RGB_I420)


def test_yuv2rgb2_cv2_1t(benchmark, i420):
    bench(benchmark, G_RGB2, "cv2-1t", cv2.cvtColor, i420[0], cv2.COLOR_YUV2RGB_I420)


def test_yuvread_10_frames(benchmark, i420):
    _, y, u, v = i420
    buf = io.BytesIO()
    mvt.yuvwrite(buf, [(y, u, v)] * 10)
    data = buf.getvalue()

    def read_all():
        with mvt.yuvopen(io.BytesIO(data)) as s:
            return sum(1 for _ in s)

    bench(benchmark, "yuvread 10 frames 1024x1024 420jpeg", "mvt", read_all)
