# Every .py file of the package is listed in the meson.build of its folder:
# a file missing here is missing from wheels and editable installs (tests/test_packaging.py checks).
py.install_sources(['__init__.py', '__init__.pyi', '_util.py', '_records.py', '_imview.py', 'py.typed'],
                   subdir: 'mvt')

foreach pkg : ['_kernels', 'data', 'validation', 'cameras', 'multiview', 'kernels', 'filters', 'monadic', 'morphology',
               'segmentation', 'features', 'hough', 'matching', 'colour', 'io', 'patterns',
               'display', 'widgets',
               'dask']  # dask: mvt.dask (issue 25), needs the dask extra at run time
  subdir(pkg)
endforeach

# The data tables and images, installed as mvt/data so a wheel is self-contained.
install_subdir('../data', install_dir: py.get_install_dir() / 'mvt', exclude_files: ['README.md'])
