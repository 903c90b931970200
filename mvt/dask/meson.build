py.install_sources(['__init__.py', '_core.py', 'filters.py', 'label.py', 'canny.py', 'io.py'],
                   subdir: 'mvt/dask')
