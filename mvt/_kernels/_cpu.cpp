// What the processor running mvt can do, for mvt._kernels.load: which build of a kernel to use.
//
// Kernels listed in simd_kernels (mvt/_kernels/meson.build) are compiled twice on x86-64: for
// the baseline instruction set every x86-64 processor has, and with AVX2 as NAME_avx2. The AVX2
// build is only imported where avx2() is true, so one wheel runs on every processor.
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

static PyMethodDef methods[] = {
    {"avx2", avx2, METH_NOARGS, "avx2() -> bool: whether this processor and OS run AVX2 code."},
    {nullptr, nullptr, 0, nullptr},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_cpu", "Processor features.", -1,
                                    methods};

PyMODINIT_FUNC PyInit__cpu(void) { return PyModule_Create(&module); }
