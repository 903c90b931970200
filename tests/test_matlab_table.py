"""docs/matlab.csv, the "Coming from MATLAB" table: one row per public name, and every mvt call
in it runs (on the small sample inputs set up here, headless: matplotlib's Agg backend, a video
file for the camera, a local HTTP server for the web camera, a Python that exits at once as the
image viewer)."""

from __future__ import annotations

import csv
import http.server
import io
import sys
import threading
from pathlib import Path

import numpy as np
import pytest

import mvt
from mvt.validation.harness import manual_names

TABLE = Path(__file__).resolve().parents[1] / "docs" / "matlab.csv"
COLUMNS = ["manual_name", "matlab_call", "mvt_call", "notes"]


def _rows() -> list[dict[str, str]]:
    with TABLE.open(newline="") as f:
        reader = csv.DictReader(f)
        assert reader.fieldnames == COLUMNS
        return list(reader)


ROWS = _rows()


def test_one_row_per_public_name():
    names = [r["manual_name"] for r in ROWS]
    assert len(names) == len(set(names)), "a name has two rows"
    assert sorted(names) == sorted(manual_names())


@pytest.mark.parametrize("row", ROWS, ids=lambda r: r["manual_name"])
def test_row_is_complete(row):
    assert all(row[c].strip() for c in COLUMNS), row
    # the mvt call uses the function the row is about (not a stand-in)
    assert f"mvt.{row['manual_name']}" in row["mvt_call"], row


class _Jpeg(http.server.BaseHTTPRequestHandler):
    body = b""

    def log_message(self, *args):
        pass

    def do_GET(self):  # noqa: N802 -- the http.server API
        self.send_response(200)
        self.send_header("Content-Type", "image/jpeg")
        self.send_header("Content-Length", str(len(self.body)))
        self.end_headers()
        self.wfile.write(self.body)


@pytest.fixture(scope="module")
def setup(tmp_path_factory):
    """The sample inputs the table's calls use, written independently of mvt's writers."""
    cv2 = pytest.importorskip("cv2")
    from PIL import Image

    tmp = tmp_path_factory.mktemp("matlab")
    im = mvt.data.camera()[::4, ::4]
    rgb = mvt.data.astronaut()[::4, ::4]
    rng = np.random.default_rng(0)
    C = mvt.camcalp(mvt.pulnix())
    cube = mvt.mkcube(1)
    xyz = np.vstack([cube, rng.uniform(-1, 1, (6, 3))])
    points = rng.random((20, 3))
    uv0 = mvt.camera(C, points, mvt.transl(0, 0, 4))
    uvf = mvt.camera(C, points, mvt.transl(0, 0, 4), mvt.transl(1, 1, 0) @ mvt.trotx(0.5))
    planar = [[0, 0.3, 0], [-1, -1, 0], [-1, 1, 0], [1, -1, 0], [1, 1, 0]]
    Pa = mvt.camera(C, planar, mvt.transl(0, 0, 8))
    Pb = mvt.camera(C, planar, mvt.transl(0, 0, 8), mvt.transl(2, 1, 0) @ mvt.trotx(0.5))
    g = np.arange(-3, 4) * 0.05
    grid = np.array([[x, y, 0.0] for x in g for y in g])
    Cc = mvt.camcalp_c(mvt.CameraParams(f=8e-3, u0=320, v0=240, px=1e5, py=1e5),
                       mvt.transl(0.1, -0.05, -1.0) @ mvt.trotx(0.4) @ mvt.troty(-0.3))
    x, y = np.meshgrid(np.arange(9.0), np.arange(7.0))
    # files: PGM, PPM and YUV4MPEG2 written byte by byte, a malformed PGM, an MJPG video
    pgm = tmp / "grey.pgm"
    pgm.write_bytes(b"P5\n4 2\n255\n" + bytes(range(0, 160, 20)))
    ppm = tmp / "colour.ppm"
    ppm.write_bytes(b"P6\n2 1\n255\n" + bytes([255, 0, 0, 0, 0, 255]))
    bad_pgm = tmp / "bad.pgm"
    bad_pgm.write_bytes(b"P5\n4 2\n255\n" + bytes(3))  # 3 of 8 pixels
    y4m = tmp / "clip.y4m"
    y4m.write_bytes(b"YUV4MPEG2 W4 H2 F25:1 C420jpeg\n"
                    + 2 * (b"FRAME\n" + bytes([100] * 8 + [128] * 2 + [140] * 2)))
    video = tmp / "grab.avi"
    writer = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"MJPG"), 30, (32, 24))
    for k in range(3):
        writer.write(np.full((24, 32, 3), 40 * k, np.uint8))
    writer.release()
    buf = io.BytesIO()
    Image.fromarray(rgb).save(buf, "JPEG")
    _Jpeg.body = buf.getvalue()
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), _Jpeg)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    with mvt.yuvopen(y4m) as s:
        frame = mvt.yuvread(s)
    ns = {
        "np": np, "mvt": mvt, "im": im, "rgb": rgb, "cp": mvt.pulnix(), "C": C, "cube": cube,
        "D": np.hstack([xyz, mvt.camera(C, xyz, mvt.transl(0, 0, 5))]),
        "Dt": np.hstack([grid, mvt.camera(Cc, grid)]),
        "uv0": uv0, "uvf": uvf, "F": mvt.fmatrix(uv0, uvf), "Pa": Pa, "Pb": Pb,
        "H": mvt.homography(Pa, Pb),
        "bw": mvt.testpattern("dots", 128, 32, 10),
        "edges": mvt.testpattern("squares", 64, 64, 32),
        "lam": np.arange(400, 701, 10) * 1e-9,
        "surf": -((x - 4.3) ** 2) - (y - 2.8) ** 2,
        "tmp": str(tmp), "pgm": str(pgm), "ppm": str(ppm), "bad_pgm": str(bad_pgm),
        "y4m": str(y4m), "video": str(video), "frame": frame,
        "url": f"http://127.0.0.1:{server.server_address[1]}/image.jpg",
        "viewer": [sys.executable, "-c", "pass"],  # a viewer that exits at once
        "identity_filter": [sys.executable, "-c",
                            "import sys; sys.stdout.buffer.write(sys.stdin.buffer.read())"],
    }
    yield ns
    server.shutdown()
    server.server_close()


@pytest.mark.parametrize("row", ROWS, ids=lambda r: r["manual_name"])
def test_mvt_call_runs(row, setup):
    ns = dict(setup)
    with mvt.yuvopen(ns["y4m"]) as stream:
        ns["stream"] = stream
        exec(compile(row["mvt_call"], f"matlab.csv:{row['manual_name']}", "exec"), ns)
