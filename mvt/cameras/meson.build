py.install_sources(['__init__.py', 'transforms.py', 'params.py', 'projection.py',
                    'gcamera.py', 'calibration.py'], subdir: 'mvt/cameras')
