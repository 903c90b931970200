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

# The kernels whose loops gain from wider vectors are also compiled with AVX2 on x86-64, as
# NAME_avx2; load() imports that build only where _cpu.avx2() says the processor runs it, so a
# wheel still runs on every x86-64 processor. -ffp-contract=off: no fused multiply-adds, so both
# builds (and the plain Python) round alike.
simd_kernels = ['_sepconv', '_morph', '_harris', '_match', '_rank']
avx2_args = []
if use_pythran and host_machine.cpu_family() == 'x86_64'
  cxx = meson.get_compiler('cpp')
  if cxx.has_argument('-mavx2') and cxx.has_argument('-ffp-contract=off')
    avx2_args = ['-mavx2', '-ffp-contract=off']
    py.extension_module('_cpu', '_cpu.cpp', install: true, subdir: 'mvt/_kernels')
  endif
endif

py.install_sources(['__init__.py'], subdir: 'mvt/_kernels')
foreach k : kernels
  fs.copyfile(k + '.py', k + '_py.py', install: true,
              install_dir: py.get_install_dir() / 'mvt' / '_kernels')
  if use_pythran
    cpp = custom_target(k + '_cpp', input: k + '.py', output: k + '.cpp',
                        command: [pythran, '-E', '@INPUT@', '-o', '@OUTPUT@'])
    py.extension_module(k, cpp, dependencies: pythran_dep, override_options: ['optimization=3'],
                        install: true, subdir: 'mvt/_kernels')
    if avx2_args.length() > 0 and simd_kernels.contains(k)
      # pythran names the module after its output file: PyInit_NAME_avx2
      cpp_avx2 = custom_target(k + '_avx2_cpp', input: k + '.py', output: k + '_avx2.cpp',
                               command: [pythran, '-E', '@INPUT@', '-o', '@OUTPUT@'])
      py.extension_module(k + '_avx2', cpp_avx2, dependencies: pythran_dep, cpp_args: avx2_args,
                          override_options: ['optimization=3'], install: true,
                          subdir: 'mvt/_kernels')
    endif
  endif
endforeach
