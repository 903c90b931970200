py.install_sources(['__init__.py', '_conv.py'], subdir: 'mvt/filters')
