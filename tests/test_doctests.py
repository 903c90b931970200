"""Every docstring Example of the installed modules runs as written (one mechanism for all).

The modules are found by importing mvt's subpackages with pkgutil, as a user's installation
imports them; the kernel sources under mvt/_kernels are not modules of the installed package
(an editable or wheel build imports their compiled form), so only mvt._kernels itself is run.
``__main__`` modules are left out: importing one runs it. An example may carry
``# doctest: +SKIP`` only with a reason on the same line (checked below).

Every example runs with ``np`` (NumPy), ``mvt`` and every public name of ``mvt.__all__`` in
its namespace, the equivalent of ``import numpy as np; import mvt; from mvt import *``, plus
the module's own names; ELLIPSIS and NORMALIZE_WHITESPACE are on.
"""

from __future__ import annotations

import doctest
import importlib
import pkgutil
import re

import numpy as np
import pytest

import mvt

OPTIONS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE
# NumPy's default printing: the examples show it, and importing colour-science (as the
# validation checks do) switches the whole process to legacy="1.13" printing
NUMPY_PRINT = dict(edgeitems=3, infstr="inf", linewidth=75, nanstr="nan", precision=8,
                   suppress=False, threshold=1000, formatter=None, sign="-", floatmode="maxprec",
                   legacy=False)


def _modules() -> list[str]:
    names = ["mvt"]
    for info in pkgutil.walk_packages(mvt.__path__, prefix="mvt."):
        parts = info.name.split(".")
        if parts[-1] == "__main__" or (len(parts) > 2 and parts[1] == "_kernels"):
            continue
        names.append(info.name)
    return sorted(names)


MODULES = _modules()


def _globs(module) -> dict:
    public = {n: getattr(mvt, n) for n in mvt.__all__}
    return {**public, "np": np, "mvt": mvt, **vars(module)}


def _tests(name: str) -> list[doctest.DocTest]:
    module = importlib.import_module(name)
    finder = doctest.DocTestFinder(exclude_empty=True)
    # only the docstrings defined in this module (a re-export is run where it is defined)
    return [t for t in finder.find(module, name, globs=_globs(module))
            if t.examples and _defined_in(t, module)]


def _defined_in(test: doctest.DocTest, module) -> bool:
    return test.filename is None or test.filename == getattr(module, "__file__", None)


WITH_EXAMPLES = [m for m in MODULES if _tests(m)]


def test_modules_are_collected():
    # the chapters' subpackages and their modules, not the kernel sources
    assert "mvt.io.pnm" in MODULES and "mvt.features.blobs" in MODULES
    assert "mvt.validation.harness" in MODULES
    assert not [m for m in MODULES if m.startswith("mvt._kernels.")]
    assert len(MODULES) > 60, MODULES
    assert len(WITH_EXAMPLES) > 40, WITH_EXAMPLES


@pytest.mark.parametrize("name", WITH_EXAMPLES)
def test_examples(name):
    tests = _tests(name)
    runner = doctest.DocTestRunner(optionflags=OPTIONS)
    with np.printoptions(**NUMPY_PRINT):
        for t in tests:
            runner.run(t)
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {name}"


_SKIP = re.compile(r"#\s*doctest:.*\+SKIP(.*)$")


def test_every_skip_says_why():
    unexplained = []
    for name in MODULES:
        for t in _tests(name):
            for ex in t.examples:
                if ex.options.get(doctest.SKIP):
                    line = ex.source.rstrip("\n").splitlines()[0]
                    m = _SKIP.search(ex.source)
                    reason = m.group(1).strip(" ,;:-#") if m else ""
                    if len(reason) < 10:
                        unexplained.append(f"{t.name}: {line}")
    assert not unexplained, "+SKIP without a reason:\n" + "\n".join(unexplained)


def test_every_public_function_has_an_example():
    from mvt.validation.harness import manual_names

    missing = [n for n in manual_names()
               if ">>>" not in (getattr(mvt, n).__doc__ or "")]
    assert not missing, f"no Example in the docstring of {missing}"
