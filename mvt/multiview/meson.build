py.install_sources(['__init__.py', '_estimate.py', 'homography.py', 'fundamental.py'],
                   subdir: 'mvt/multiview')
