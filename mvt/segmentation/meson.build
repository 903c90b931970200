py.install_sources(['__init__.py', 'colour.py', 'clustering.py', 'label.py'],
                   subdir: 'mvt/segmentation')
