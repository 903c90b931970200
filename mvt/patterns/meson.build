py.install_sources(['__init__.py', 'cube.py', 'testpattern.py'], subdir: 'mvt/patterns')
