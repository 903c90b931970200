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
  '_kmeans',  # issue 27: k-means' Lloyd step
]

# The kernels whose loops gain from wider vectors are also compiled with AVX2 on x86-64, as
# NAME_avx2, and those of avx512_kernels with AVX-512 F/CD/DQ/BW/VL (512-bit vectors; xsimd
# wants DQ with BW) as NAME_avx512;
# load() imports the widest build that _cpu says the processor runs, so a wheel still runs on
# every x86-64 processor. -ffp-contract=off: no fused multiply-adds, so all builds (and the
# plain Python) round alike.
simd_kernels = ['_sepconv', '_morph', '_harris', '_match', '_rank', '_canny', '_mono']
avx512_kernels = ['_sepconv', '_morph', '_harris', '_match', '_rank', '_canny', '_mono']
simd_builds = {}
# No errno from sqrt: without it gcc guards each square root with a branch, which keeps the
# loop scalar (the results are the same).
kernel_args = []
if use_pythran
  cxx = meson.get_compiler('cpp')
  kernel_args = cxx.get_supported_arguments(['-fno-math-errno'])
endif
if use_pythran and host_machine.cpu_family() == 'x86_64'
  if cxx.has_argument('-mavx2') and cxx.has_argument('-ffp-contract=off')
    simd_builds += {'avx2': ['-mavx2', '-ffp-contract=off']}
    py.extension_module('_cpu', '_cpu.cpp', install: true, subdir: 'mvt/_kernels')
    avx512 = ['-mavx512f', '-mavx512cd', '-mavx512dq', '-mavx512bw', '-mavx512vl',
              '-mprefer-vector-width=512']
    if cxx.has_multi_arguments(avx512)
      simd_builds += {'avx512': avx512 + ['-ffp-contract=off']}
    endif
  endif
endif

py.install_sources(['__init__.py'], subdir: 'mvt/_kernels')
foreach k : kernels
  fs.copyfile(k + '.py', k + '_py.py', install: true,
              install_dir: py.get_install_dir() / 'mvt' / '_kernels')
  if use_pythran
    cpp = custom_target(k + '_cpp', input: k + '.py', output: k + '.cpp',
                        command: [pythran, '-E', '@INPUT@', '-o', '@OUTPUT@'])
    py.extension_module(k, cpp, dependencies: pythran_dep, cpp_args: kernel_args,
                        override_options: ['optimization=3'], install: true, subdir: 'mvt/_kernels')
    foreach level, args : simd_builds
      if simd_kernels.contains(k) and (level == 'avx2' or avx512_kernels.contains(k))
        # pythran names the module after its output file: PyInit_NAME_avx2
        simd_cpp = custom_target(k + '_' + level + '_cpp', input: k + '.py',
                                 output: k + '_' + level + '.cpp',
                                 command: [pythran, '-E', '@INPUT@', '-o', '@OUTPUT@'])
        py.extension_module(k + '_' + level, simd_cpp, dependencies: pythran_dep,
                            cpp_args: kernel_args + args, override_options: ['optimization=3'],
                            install: true, subdir: 'mvt/_kernels')
      endif
    endforeach
  endif
endforeach
