// What the processor running mvt can do, for mvt._kernels.load: which build of a kernel to use.
//
// Kernels listed in simd_gain (mvt/_kernels/meson.build) are compiled more than once on x86-64
// when the build asks for the levels (-Dsimd=avx2,avx512, as wheels do): for the baseline
// instruction set every x86-64 processor has, with AVX2 as NAME_avx2, and with AVX-512 (F, CD,
// DQ, BW, VL) as NAME_avx512. A build is only
// imported where the probe below says the processor runs it, so one wheel runs on every
// processor.
#define PY_SSIZE_T_CLEAN
#include <Python.h>

static PyObject *avx2(PyObject *, PyObject *) {
#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__))
    // libgcc's check also asks the operating system (XGETBV) whether it saves the AVX registers
    __builtin_cpu_init();
    return PyBool_FromLong(__builtin_cpu_supports("avx2"));
#else
    Py_RETURN_FALSE;
#endif
}

static PyObject *avx512(PyObject *, PyObject *) {
#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__))
    // the extensions the NAME_avx512 builds are compiled with (those of Skylake-SP and later)
    __builtin_cpu_init();
    return PyBool_FromLong(
        __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512cd") &&
        __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw") &&
        __builtin_cpu_supports("avx512vl"));
#else
    Py_RETURN_FALSE;
#endif
}

static PyMethodDef methods[] = {
    {"avx2", avx2, METH_NOARGS, "avx2() -> bool: whether this processor and OS run AVX2 code."},
    {"avx512", avx512, METH_NOARGS,
     "avx512() -> bool: whether this processor and OS run AVX-512 F/CD/DQ/BW/VL code."},
    {nullptr, nullptr, 0, nullptr},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_cpu", "Processor features.", -1,
                                    methods};

PyMODINIT_FUNC PyInit__cpu(void) { return PyModule_Create(&module); }
