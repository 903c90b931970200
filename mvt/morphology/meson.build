py.install_sources(['__init__.py', '_network.py', '_window.py', 'morph.py', 'rank.py', 'stats.py',
                    'window.py'],
                   subdir: 'mvt/morphology')
