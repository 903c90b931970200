py.install_sources(['__init__.py', 'similarity.py', 'subpix.py'], subdir: 'mvt/matching')
