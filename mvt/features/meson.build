py.install_sources(['__init__.py', 'blobs.py', 'harris.py', 'histogram.py', 'marks.py',
                    'moments.py', 'peaks.py'], subdir: 'mvt/features')
