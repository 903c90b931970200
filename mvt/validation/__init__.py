"""mvt's validation against reference libraries (scikit-image, OpenCV, SciPy, colour-science).

The checks ship with the package, so that a build made anywhere (a wheel on another platform, a
source build with another compiler) can be checked where it is installed::

    pip install "mvt-vision[validation]"    # the reference libraries
    python -m mvt.validation -o report      # report/index.html, summary.json, functions.json

``-o`` names the report's folder (default ``./mvt-validation-report``, below the current
directory, never inside site-packages); ``-k TEXT`` runs only the checks whose name contains
TEXT. ``summary.json`` has one entry per row, ``functions.json`` one per public name of mvt
(chapter, checks, rows, worst error against tolerance, intended differences with their
reasons; for a function no reference library computes, the reason and the tests that cover
it). The exit status is 1 if any comparison failed or, for a full run, if a public name has no
row. ``make validate`` runs the same command into ``validation/report``, and the test suite
runs the same checks (``tests/test_validation.py``), so a check that fails fails the tests.

Adding a check is a few lines in a module of ``mvt/validation/checks``::

    from mvt.validation.harness import check, compare

    @check
    def kcircle_vs_disk():
        for r in range(1, 8):
            yield compare("kcircle", "skimage.morphology.disk(r)", f"r={r}",
                          mvt.kcircle(r), skimage.morphology.disk(r), tolerance=0)

A check yields :class:`~mvt.validation.harness.Row` objects (usually made by :func:`compare`);
a function with no independent equivalent gets one row from ``no_equivalent(name, reason,
tests)``, whose tests must exist (``tests/test_validation.py`` checks).
"""
