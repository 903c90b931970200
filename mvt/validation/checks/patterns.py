"""Test patterns and cube models: mkcube and mkcube2 against their geometric definition;
testpattern has no independent equivalent (its rows name the tests that check it)."""

from __future__ import annotations

import itertools

import numpy as np

import mvt
from mvt.validation.harness import check, compare, no_equivalent


def _cases():
    yield "unit cube at the origin", 1.0, (0.0, 0.0, 0.0)
    yield "side 2 at (0, 0, 5)", 2.0, (0.0, 0.0, 5.0)
    yield "side 0.3 at (1, -2, 3)", 0.3, (1.0, -2.0, 3.0)


@check
def mkcube_vs_itertools_product():
    for name, s, c in _cases():
        # the 8 sign patterns of (+-s/2, +-s/2, +-s/2), x varying fastest (product varies the
        # last factor fastest, hence the reversal); s/2 and c are exact in binary here or
        # rounded identically: tolerance 1e-15 of the coordinates
        ref = np.array([[x, y, z] for z, y, x in itertools.product((-1, 1), repeat=3)]) * s / 2
        yield compare("mkcube", "itertools.product of the +-s/2 corners, x fastest", name,
                      mvt.mkcube(s, c), ref + c, tolerance=1e-15)


@check
def mkcube2_vs_vertex_pairs():
    for name, s, c in _cases():
        v = np.array(list(itertools.product((-1, 1), repeat=3))) * s / 2 + c
        # the edges are the pairs of corners that differ in exactly one coordinate; compared
        # as an unordered set of unordered segments (Release 2's order is checked by the tests)
        ref = sorted(sorted([tuple(a), tuple(b)]) for a, b in itertools.combinations(v, 2)
                     if np.count_nonzero(a != b) == 1)
        ours = sorted(sorted([tuple(e[:3]), tuple(e[3:])]) for e in mvt.mkcube2(s, c))
        yield compare("mkcube2", "corner pairs differing in one coordinate (12 edges)", name,
                      np.array(ours), np.array(ref), tolerance=1e-15)


@check
def patterns_without_equivalent():
    yield no_equivalent(
        "testpattern", "Release 2's own synthetic images (ramps, sinusoids, dots, squares, "
        "lines); the manual's dots example and each pattern's formula are tests",
        ["tests/test_patterns.py::test_dots_manual_example",
         "tests/test_patterns.py::test_squares_manual_hough_example",
         "tests/test_patterns.py::test_rampx_and_rampy",
         "tests/test_patterns.py::test_sinusoids_on_a_non_square_image",
         "tests/test_patterns.py::test_line_follows_its_equation"])
