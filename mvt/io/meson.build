py.install_sources(['__init__.py', '_format.py', 'camera.py', 'filter.py', 'inr.py', 'pnm.py',
                    'webcam.py', 'yuv.py'], subdir: 'mvt/io')
