py.install_sources(['__init__.py', 'roi.py', 'show.py', 'viewer.py'], subdir: 'mvt/display')
