py.install_sources(['__init__.py', 'blobs.py', 'cameras.py', 'colour.py', 'display.py', 'features.py', 'filters.py', 'hough.py', 'io.py', 'kernels.py', 'matching.py', 'monadic.py', 'morphology.py', 'multiview.py', 'patterns.py', 'pnm.py', 'segmentation.py'],
                   subdir: 'mvt/validation/checks')
