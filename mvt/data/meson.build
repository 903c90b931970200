py.install_sources(['__init__.py'], subdir: 'mvt/data')
