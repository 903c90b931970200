# Wheels for Linux (x86_64, aarch64), macOS (arm64, x86_64) and Windows (AMD64) with cibuildwheel,
# configured in pyproject.toml ([tool.cibuildwheel]). Declarative only: the project's own CI
# (.ci/run) builds and tests the native Linux wheel with `make wheel`, since cibuildwheel needs
# containers and hosted runners that the development machines do not have (docs/building.md).
name: wheels

on:
  push:
    tags: ["v*"]
  pull_request:
    paths: ["meson.build", "meson.options", "mvt/**/meson.build", "pyproject.toml", ".github/workflows/wheels.yml"]
  workflow_dispatch:

jobs:
  sdist:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - run: python -m pip install build
      - run: python -m build --sdist
      - uses: actions/upload-artifact@v4
        with:
          name: sdist
          path: dist/*.tar.gz

  wheels:
    name: ${{ matrix.os }}
    runs-on: ${{ matrix.os }}
    strategy:
      fail-fast: false
      matrix:
        # ubuntu-24.04-arm builds aarch64 natively; macos-13 is x86_64, macos-14 arm64
        os: [ubuntu-latest, ubuntu-24.04-arm, macos-13, macos-14, windows-latest]
    steps:
      - uses: actions/checkout@v4
      - uses: pypa/cibuildwheel@v2.22
        env:
          CIBW_ARCHS_LINUX: ${{ matrix.os == 'ubuntu-24.04-arm' && 'aarch64' || 'x86_64' }}
      - uses: actions/upload-artifact@v4
        with:
          name: wheels-${{ matrix.os }}
          path: wheelhouse/*.whl

  publish:
    needs: [sdist, wheels]
    if: startsWith(github.ref, 'refs/tags/v')
    runs-on: ubuntu-latest
    environment: pypi
    permissions:
      id-token: write
    steps:
      - uses: actions/download-artifact@v4
        with:
          path: dist
          merge-multiple: true
      - uses: pypa/gh-action-pypi-publish@release/v1
