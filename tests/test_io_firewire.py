"""firewire: the camera grab loop through OpenCV, with a video file as the source (manual:
firewire)."""

from __future__ import annotations

import sys

import numpy as np
import pytest

import mvt
from mvt.io import Camera, YUVImage

cv2 = pytest.importorskip("cv2")

H, W, N = 48, 64, 5


@pytest.fixture(scope="module")
def video(tmp_path_factory):
    """An MJPG .avi of N frames: a moving bright square on a coloured ramp."""
    path = tmp_path_factory.mktemp("video") / "grab.avi"
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), 30, (W, H))
    assert writer.isOpened()
    for k in range(N):
        bgr = np.zeros((H, W, 3), np.uint8)
        bgr[..., 0] = np.linspace(0, 255, W, dtype=np.uint8)[None, :]
        bgr[..., 2] = np.linspace(255, 0, H, dtype=np.uint8)[:, None]
        bgr[10:20, 8 * k:8 * k + 10] = 255
        writer.write(bgr)
    writer.release()
    return path


def opencv_frames(path) -> list[np.ndarray]:
    cap = cv2.VideoCapture(str(path))
    frames = []
    while True:
        ok, bgr = cap.read()
        if not ok:
            break
        frames.append(bgr)
    cap.release()
    return frames


def test_rgb_grab_loop(video):
    reference = opencv_frames(video)
    assert len(reference) == N
    cam = mvt.firewire(video, "rgb", 30)
    assert isinstance(cam, Camera) and (cam.width, cam.height) == (W, H)
    grabbed = []
    while (im := mvt.firewire(cam)) is not None:
        grabbed.append(im)
    cam.close()
    assert len(grabbed) == N and cam.frame == N
    for im, bgr in zip(grabbed, reference, strict=True):
        assert im.shape == (H, W, 3) and im.dtype == np.uint8
        np.testing.assert_array_equal(im, bgr[..., ::-1])  # RGB order, rows as captured
    # the square moves right by 8 pixels per frame, near the top
    assert grabbed[0][15, 4].min() > 200 and grabbed[2][15, 20].min() > 200


def test_mono_frames_and_iteration(video):
    reference = opencv_frames(video)
    with mvt.firewire(str(video), color="mono") as cam:
        frames = list(cam)
    assert len(frames) == N
    for im, bgr in zip(frames, reference, strict=True):
        assert im.shape == (H, W) and im.dtype == np.uint8
        np.testing.assert_array_equal(im, cv2.cvtColor(bgr, cv2.COLOR_BGR2GRAY))
    assert cam.closed
    with pytest.raises(ValueError, match="closed"):
        cam.read()


def test_yuv_frames_are_422(video):
    with mvt.firewire(video, "yuv") as cam:
        frame = mvt.firewire(cam)
    assert isinstance(frame, YUVImage)
    assert frame.y.shape == (H, W) and frame.u.shape == frame.v.shape == (H, W // 2)
    rgb = opencv_frames(video)[0][..., ::-1].astype(float)
    luma = 16 + 219 / 255 * (0.299 * rgb[..., 0] + 0.587 * rgb[..., 1] + 0.114 * rgb[..., 2])
    assert np.abs(frame.y - luma).max() <= 0.5 + 1e-9
    # converting back replicates the chroma pairs: close to the frame (MJPG chroma is smooth)
    back = mvt.yuv2rgb2(frame.y, frame.u, frame.v).astype(int)
    assert np.median(np.abs(back - rgb)) <= 3


@pytest.mark.parametrize("asked, chosen", [(30, 30), (100, 60), (20, 15), (7.5, 7.5),
                                           (2, 1.875)])
def test_framerate_is_the_largest_standard_rate_not_above(video, asked, chosen):
    with mvt.firewire(video, "rgb", asked) as cam:
        assert cam.framerate == chosen


@pytest.mark.parametrize("args, exc, match", [
    ((0, "bgr"), ValueError, "'color' must be one of 'mono', 'rgb', 'yuv'"),
    ((0, "rgb", 1), ValueError, "'framerate' must be at least 1.875"),
    ((0, "rgb", -5), ValueError, "'framerate' must be > 0"),
    ((0, "rgb", "fast"), TypeError, "'framerate'"),
    ((-1,), ValueError, "camera index >= 0"),
    ((True,), TypeError, "'device'"),
    ((3.5,), TypeError, "'device'"),
])
def test_argument_errors(args, exc, match):
    with pytest.raises(exc, match="firewire: .*" + match):
        mvt.firewire(*args)


def test_no_such_device(tmp_path):
    with pytest.raises(OSError, match="firewire: cannot open the camera .*missing.avi"):
        mvt.firewire(tmp_path / "missing.avi")


def test_without_opencv(monkeypatch, video):
    monkeypatch.setitem(sys.modules, "cv2", None)  # import cv2 now fails
    with pytest.raises(ImportError, match="firewire needs OpenCV.*mvt\\[camera\\]"):
        mvt.firewire(video)
