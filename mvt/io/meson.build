py.install_sources(['__init__.py', '_format.py', 'capture.py', 'filter.py', 'inr.py', 'netcam.py',
                    'pnm.py', 'yuv.py'], subdir: 'mvt/io')
