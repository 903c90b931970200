py.install_sources(['__init__.py', '_conv.py', 'linear.py'], subdir: 'mvt/filters')
