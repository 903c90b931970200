"""mvt's validation against reference libraries (scikit-image, OpenCV, SciPy, colour-science).

``python -m validation`` (``make validate``) runs every check registered in ``validation/checks``
and writes ``validation/report/index.html`` and ``validation/report/summary.json``. The test suite
runs the same checks (``tests/test_validation.py``), so a check that fails fails the tests.

Adding a check is a few lines in a module of ``validation/checks``::

    from validation.harness import check, compare

    @check
    def kcircle_vs_disk():
        for r in range(1, 8):
            yield compare("kcircle", "skimage.morphology.disk(r)", f"r={r}",
                          mvt.kcircle(r), skimage.morphology.disk(r), tolerance=0)

A check yields :class:`~validation.harness.Row` objects (usually made by :func:`compare`).
"""
