"""mvt.dask at scale: ilabel and a smooth+threshold+label+blobs pipeline on a LocalCluster.

Run by hand (not collected by pytest; it takes minutes and gigabytes):

    python -m benchmarks.dask_scaling --size 16384 --chunk 512 --workers 1 2

For each worker count it starts a LocalCluster (one thread per worker, processes), makes a
synthetic binary image lazily from global coordinates (regions cross every chunk seam; nothing
is embedded in the graph), and reports the wall time of ``ilabel`` (plan + the lazy label image
reduced to its maximum), of the pipeline ``ismooth -> > -> iblobs`` (to the blob table), and the
peak resident memory of each worker process. With ``--dask-image`` and dask-image installed it
also times ``dask_image.ndmeasure.label`` on the same blocks.

Measured here (2026-12-18, 2 cores shared with six other sessions, load average 10-14, this
run at nice 10, so the workers got a fraction of a core each; connect=8):

- 16384^2, 1024 blocks of 512^2, 2 workers: ilabel 354 s (plan 199 s), 24,980 regions, peak
  worker RSS 268 MiB; smooth+threshold+iblobs 427 s, 31,124 blobs, peak RSS 308 MiB.
- 8192^2, 256 blocks: 1 worker ilabel 46 s, pipeline 98 s (peak RSS 235 MiB); 2 workers
  ilabel 36 s, pipeline 42 s (peak RSS 287 MiB).
- 4096^2, 64 blocks, synchronous scheduler in one process: plan 2.1 s + label image 1.4 s,
  against 0.43 s for mvt.ilabel in memory (the same labels).
- dask-image is not installed here: no comparison.
"""

from __future__ import annotations

import argparse
import resource
import time

import numpy as np


def _field_block(block: np.ndarray, block_info: dict | None = None) -> np.ndarray:
    """Grey discs on a 97 x 89 grid (not aligned with any chunking) with radii varying by
    cell, joined by thin bars along every 5th grid row: regions cross every seam, and the
    bars run across the whole image. Integer arithmetic only, so making a block costs little
    next to labelling it."""
    (y0, y1), (x0, x1) = block_info[None]["array-location"]
    y = np.arange(y0, y1, dtype=np.int64)[:, None]
    x = np.arange(x0, x1, dtype=np.int64)[None, :]
    r = 20 + (x // 97 * 7 + y // 89 * 13) % 25
    disc = (x % 97 - 48) ** 2 + (y % 89 - 44) ** 2 <= r * r
    bar = ((y // 89) % 5 == 0) & (np.abs(y % 89 - 44) <= 1)
    return np.where(disc | bar, 200, 60).astype(np.uint8)


def _peak_rss_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def main() -> None:
    import dask.array as da
    from distributed import Client, LocalCluster

    import mvt.dask as md

    p = argparse.ArgumentParser()
    p.add_argument("--size", type=int, default=16384)
    p.add_argument("--chunk", type=int, default=512)
    p.add_argument("--workers", type=int, nargs="+", default=[2])
    p.add_argument("--memory-limit", default="4GiB")
    p.add_argument("--dask-image", action="store_true")
    args = p.parse_args()
    n, c = args.size, args.chunk
    for workers in args.workers:
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                          dashboard_address=":0", memory_limit=args.memory_limit) as cluster, \
                Client(cluster) as client:
            grey = da.zeros((n, n), np.uint8, chunks=c).map_blocks(_field_block, dtype=np.uint8)
            binary = grey > 150
            t0 = time.perf_counter()
            L = md.ilabel(binary, 8)
            t_plan = time.perf_counter() - t0
            top = int(L.labels.max().compute())
            t_label = time.perf_counter() - t0
            assert top == L.maxlabel
            rss_label = client.run(_peak_rss_mib)
            t0 = time.perf_counter()
            blobs = md.iblobs(md.ismooth(grey, 2) > 150, 8).compute()
            t_pipe = time.perf_counter() - t0
            rss = client.run(_peak_rss_mib)
            print(f"{n}x{n}, {binary.numblocks[0] * binary.numblocks[1]} blocks of {c}, "
                  f"{workers} worker(s): ilabel {t_label:.1f} s (plan {t_plan:.1f} s), "
                  f"{L.maxlabel} regions; peak worker RSS after ilabel "
                  f"{max(rss_label.values()):.0f} MiB; pipeline smooth+threshold+iblobs "
                  f"{t_pipe:.1f} s, {len(blobs)} blobs; peak worker RSS "
                  f"{max(rss.values()):.0f} MiB", flush=True)
            if args.dask_image:
                try:
                    from dask_image.ndmeasure import label as di_label
                except ImportError:
                    print("dask-image is not installed: no comparison")
                else:
                    t0 = time.perf_counter()
                    lab, num = di_label(binary, structure=np.ones((3, 3)))
                    num = int(num.compute())
                    int(lab.max().compute())
                    print(f"dask-image label (foreground only): {time.perf_counter() - t0:.1f} s, "
                          f"{num} regions")


if __name__ == "__main__":
    main()
