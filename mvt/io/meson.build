py.install_sources(['__init__.py', '_format.py', 'pnm.py'], subdir: 'mvt/io')
