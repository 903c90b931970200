py.install_sources(['__init__.py', '_tables.py', 'planck.py', 'cie.py', 'rgb.py', 'spectra.py'],
                   subdir: 'mvt/colour')
