py.install_sources(['__init__.py', 'ops.py'], subdir: 'mvt/monadic')
