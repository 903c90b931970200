py.install_sources(['__init__.py', '_base.py', 'camera.py', 'image.py', 'trainseg.py',
                    '_view.js', 'idisp.js', 'roi.js', 'trainseg.js', 'camera.js', 'widgets.css'],
                   subdir: 'mvt/widgets')
