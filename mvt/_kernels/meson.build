# Each kernel source NAME.py is compiled with pythran to the extension mvt._kernels.NAME and also
# installed unchanged as mvt._kernels.NAME_py, the plain-Python fallback (MVT_PURE_PYTHON=1).
# Add a kernel here only after it compiles by hand (see mvt/_kernels/README.md): a kernel that does
# not compile breaks the editable build, and so every `import mvt`.
# Longest compile first (measured, .ninja_log): on two cores the build then ends with the short
# ones instead of one core idling while the other compiles _canny or _morph alone.
kernels = [
  '_canny',
  '_morph',
  '_rank',
  '_rect',
  '_sepconv',
  '_regions',
  '_match',
  '_harris',
  '_sobel',
  '_laplace',
  '_label',
  '_mono',
  '_hough',
  '_moments',
  '_kmeans',
  '_colour',
  '_mv',
  '_pnm',
]

# The kernels whose loops gain from wider vectors can also be compiled for AVX2 (NAME_avx2) and
# AVX-512 F/CD/DQ/BW/VL (NAME_avx512; xsimd wants DQ with BW) on x86-64, when -Dsimd asks for the
# level (wheels: -Dsimd=avx2,avx512; a source build by default builds the baseline only, which
# every x86-64 processor runs). load() imports the widest build that _cpu says the processor runs.
# A kernel is listed for a level only where a benchmark showed it >= 15 % faster than the next
# narrower build (mvt/_kernels/README.md has the numbers): every other variant would cost compile
# time for nothing. -ffp-contract=off: no fused multiply-adds, so all builds (and the plain
# Python) round alike.
# Measured here (CPU time of one thread, 1024x1024, the better of two alternating runs, AVX2
# build against baseline): icanny float64 42.5 -> 23.9 ms (-44 %), imono uint8 -31 %, irank
# 5x5 median uint8 -27 %, imorph max kcircle(3) float64 -24 % (5x5 min uint8 -4 %); below 15 %,
# so baseline only: ismooth uint8 -6 % and float64 -11 %, iharris -6 %, imatch 0 %. AVX-512
# over AVX2 (an earlier machine with AVX-512): 5x5 median -18 %; imorph uint8 5x5 -13 %,
# ismooth -11 %, iharris -2 %, imatch's direct sums -31 % in the kernel but about -11 % of
# the call. yuv2rgb2 1024x1024 4:2:0 uint8 (_colour.yuv_rgb8, integer arithmetic): 4.0 -> 1.6 ms.
# _sepconv once its loops read rows through 1-D views (so that they vectorise at all), sepconv
# 2048x2048 9x9 baseline -> AVX2: uint8 20.9 -> 17.0 ms (-19 %), float64 21.5 -> 14.4 (-33 %).
# issue 27 (feat): _match's AVX2 build, bit-identical, halves zncc_normalise (the FFT path's
# normalisation, w2=15 search=32: 40 -> 20 us, w2=20 search=60: 130 -> 62 us) and cuts the
# direct sums (w2=7, search=7) 19.8 -> 13.4 us; compile: +7.5 s of CPU. _harris, now that its
# smoothing is scalar loops (_vsmooth, _hsmooth): iharris 512 4.49 -> 3.49 ms, 2048 93.6 ->
# 73.0 ms (-22 %), bit-identical; compile: about +20 s of CPU.
# issue 27 (yuv): _hough's votes, four angles per pass, 512x512 edges, 180 angles: Nd 512
# 11.1 -> 9.5 ms (-15 %), Nd 64 12.2 -> 9.5 ms (-22 %), bit-identical; compile: +4.4 s of CPU.
simd_gain = {
  'avx2': ['_canny', '_morph', '_rank', '_rect', '_mono', '_colour', '_sepconv', '_match',
           '_harris', '_hough'],
  'avx512': ['_rank'],
}
simd_flags = {
  'avx2': ['-mavx2'],
  'avx512': ['-mavx512f', '-mavx512cd', '-mavx512dq', '-mavx512bw', '-mavx512vl',
             '-mprefer-vector-width=512'],
}
simd_builds = {}
# No errno from sqrt: without it gcc guards each square root with a branch, which keeps the
# loop scalar (the results are the same).
kernel_args = []
if use_pythran
  cxx = meson.get_compiler('cpp')
  kernel_args = cxx.get_supported_arguments(['-fno-math-errno'])
endif
if use_pythran and host_machine.cpu_family() == 'x86_64' and get_option('simd').length() > 0
  foreach level : get_option('simd')
    args = simd_flags[level] + ['-ffp-contract=off']
    if not cxx.has_multi_arguments(args)
      error('-Dsimd=' + level + ': the C++ compiler does not take ' + ' '.join(args))
    endif
    simd_builds += {level: args}
  endforeach
  py.extension_module('_cpu', '_cpu.cpp', install: true, subdir: 'mvt/_kernels')
endif
variant = [py, files('../../tools/pythran_variant.py')]
# What was built for which level, for load() and mvt.SIMD (no failed imports to find out).
built = []
foreach level, args : simd_builds
  built += '\'@0@\': @1@'.format(level, simd_gain[level])
endforeach
configure_file(output: '_builds.py', install: true, install_dir: py.get_install_dir() / 'mvt' / '_kernels',
               configuration: {'BUILDS': '{' + ', '.join(built) + '}'},
               input: '_builds.py.in')

py.install_sources(['__init__.py'], subdir: 'mvt/_kernels')
# The numpy backend (MVT_BACKEND=numpy, the default without a compiler): the vectorised
# NumPy/SciPy form of each kernel NAME.py, installed whether or not pythran is used.
py.install_sources(['_canny_np.py', '_colour_np.py', '_harris_np.py', '_hough_np.py', '_kmeans_np.py',
                    '_label_np.py', '_laplace_np.py', '_match_np.py', '_moments_np.py',
                    '_mono_np.py', '_morph_np.py', '_pnm_np.py', '_rank_np.py', '_rect_np.py',
                    '_regions_np.py', '_sepconv_np.py', '_sobel_np.py'],
                   subdir: 'mvt/_kernels')
# issue 27 (engineer mv): _mv, the conditioning and design matrices of fmatrix and homography,
# homography RANSAC's per-block steps and sample replay (15.3 s of CPU and 0.35 GB, ninja -j1;
# baseline build only: its loops are sums in NumPy's order and call overhead)
py.install_sources(['_mv_np.py'], subdir: 'mvt/_kernels')
foreach k : kernels
  fs.copyfile(k + '.py', k + '_py.py', install: true,
              install_dir: py.get_install_dir() / 'mvt' / '_kernels')
  if use_pythran
    cpp = custom_target(k + '_cpp', input: k + '.py', output: k + '.cpp',
                        command: [pythran, '-E', '@INPUT@', '-o', '@OUTPUT@'])
    py.extension_module(k, cpp, dependencies: pythran_dep, cpp_args: kernel_args,
                        override_options: ['optimization=3'], install: true, subdir: 'mvt/_kernels')
    foreach level, args : simd_builds
      if simd_gain[level].contains(k)
        # the same C++ under the names NAME_level (PyInit_NAME_level, its own namespace)
        simd_cpp = custom_target(k + '_' + level + '_cpp', input: cpp,
                                 output: k + '_' + level + '.cpp',
                                 command: variant + [k, level, '@INPUT@', '@OUTPUT@'])
        py.extension_module(k + '_' + level, simd_cpp, dependencies: pythran_dep,
                            cpp_args: kernel_args + args, override_options: ['optimization=3'],
                            install: true, subdir: 'mvt/_kernels')
      endif
    endforeach
  endif
endforeach
