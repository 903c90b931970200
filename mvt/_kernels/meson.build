# Each kernel source NAME.py is compiled with pythran to the extension mvt._kernels.NAME and also
# installed unchanged as mvt._kernels.NAME_py, the plain-Python fallback (MVT_PURE_PYTHON=1).
# Add a kernel here only after it compiles by hand (see mvt/_kernels/README.md): a kernel that does
# not compile breaks the editable build, and so every `import mvt`.
kernels = [
  '_pnm',
  '_canny',
  '_sepconv',
  '_mono',
  '_sobel',
  '_laplace',
  '_hough',
  '_harris',
  '_match',
  '_morph',
  '_rank',
  '_colour',
  '_label',
  '_regions',
  '_moments',
]

py.install_sources(['__init__.py'], subdir: 'mvt/_kernels')
foreach k : kernels
  fs.copyfile(k + '.py', k + '_py.py', install: true,
              install_dir: py.get_install_dir() / 'mvt' / '_kernels')
  if use_pythran
    cpp = custom_target(k + '_cpp', input: k + '.py', output: k + '.cpp',
                        command: [pythran, '-E', '@INPUT@', '-o', '@OUTPUT@'])
    py.extension_module(k, cpp, dependencies: pythran_dep, override_options: ['optimization=3'],
                        install: true, subdir: 'mvt/_kernels')
  endif
endforeach
