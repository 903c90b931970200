"""Every validation check (validation/checks) passes: the report's rows are tests too."""

from __future__ import annotations

import pytest

pytest.importorskip("skimage")
pytest.importorskip("cv2")

from mvt.validation.harness import discover, run_check  # noqa: E402

CHECKS = discover()


@pytest.mark.parametrize("key", sorted(CHECKS))
def test_validation_check(key):
    rows = list(run_check(key, CHECKS[key]))
    assert rows, f"check {key} produced no comparison"
    failed = [r for r in rows if not r.passed]
    assert not failed, "\n".join(
        f"{r.function} vs {r.reference} on {r.input}: {r.max_error:.3g} > {r.tolerance:.3g} "
        f"{r.detail}" for r in failed)
