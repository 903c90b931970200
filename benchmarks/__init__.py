"""mvt benchmarks against OpenCV, scikit-image and SciPy: `make bench`."""
