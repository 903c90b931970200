py.install_sources(['__init__.py', 'peaks.py', 'show.py', 'transform.py'], subdir: 'mvt/hough')
