py.install_sources(['__init__.py', '__main__.py', 'harness.py'], subdir: 'mvt/validation')
subdir('checks')
