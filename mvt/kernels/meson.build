py.install_sources(['__init__.py', 'gaussian.py', 'shapes.py'], subdir: 'mvt/kernels')
