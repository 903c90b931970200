py.install_sources(['__init__.py', '_conv.py', 'canny.py', 'crossings.py', 'linear.py'],
                   subdir: 'mvt/filters')
