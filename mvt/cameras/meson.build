py.install_sources(['__init__.py', 'transforms.py'], subdir: 'mvt/cameras')
