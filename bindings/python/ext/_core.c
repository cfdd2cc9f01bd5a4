/*
 * _core.c -- optri._core, the C layer of the Python package.
 *
 * Thin on purpose: it turns numpy arrays into the core's types, checks
 * shapes with messages that name the argument, calls optri_rig_init() and
 * optri_rig_triangulate_batch() with the GIL released, and maps status codes
 * to exceptions.  There is no geometry here.  The cv2-compatible argument
 * handling (input forms, the dtype policy) is one level up, in Python
 * (optri/_cv2.py), where it reads best; this layer still checks everything
 * it relies on, so that no input from Python can crash it.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include <math.h>

#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include "optri/optri.h"
#include "optri/status.h"

/* Results are produced CHUNK points at a time into a scratch buffer (one
 * optri_result_t is ~170 bytes), then scattered into the numpy outputs: a
 * bounded buffer whatever the batch size, large enough that the per-call
 * overhead of the core and the GIL hand-over between chunks do not show. */
#define CHUNK 2048

/* A real-valued array of ndim dimensions as contiguous float64 (a new
 * reference), or NULL with TypeError/ValueError naming `what`.  Integer and
 * bool inputs are converted exactly; complex, object and string dtypes are
 * refused rather than truncated. */
static PyArrayObject *as_double(PyObject *obj, const char *what, int ndim)
{
    PyArrayObject *a = (PyArrayObject *)PyArray_FROM_O(obj);
    if (!a) {
        PyErr_Clear();
        PyErr_Format(PyExc_TypeError, "%s: expected a numeric array, got %.100s", what,
                     Py_TYPE(obj)->tp_name);
        return NULL;
    }
    const int type = PyArray_TYPE(a);
    if (!(PyTypeNum_ISFLOAT(type) || PyTypeNum_ISINTEGER(type) || PyTypeNum_ISBOOL(type))) {
        PyObject *name = PyObject_Str((PyObject *)PyArray_DESCR(a));
        PyErr_Format(PyExc_TypeError, "%s: dtype %S is not a real number type", what,
                     name ? name : Py_None);
        Py_XDECREF(name);
        Py_DECREF(a);
        return NULL;
    }
    if (PyArray_NDIM(a) != ndim) {
        PyErr_Format(PyExc_ValueError, "%s: expected a %d-D array, got %d-D", what, ndim,
                     PyArray_NDIM(a));
        Py_DECREF(a);
        return NULL;
    }
    PyArrayObject *d = (PyArrayObject *)PyArray_FROM_OTF((PyObject *)a, NPY_DOUBLE,
                                                         NPY_ARRAY_IN_ARRAY | NPY_ARRAY_FORCECAST);
    Py_DECREF(a);
    return d;
}

/* ValueError "<msg>, got <v>" (PyErr_Format has no conversion for a double). */
static void value_error_double(const char *msg, double v)
{
    char *s = PyOS_double_to_string(v, 'r', 0, Py_DTSF_ADD_DOT_0, NULL);
    PyErr_Format(PyExc_ValueError, "%s, got %s", msg, s ? s : "?");
    PyMem_Free(s);
}

/* The exception for a status the core returned for the whole call. */
static void raise_status(optri_status_t st, const char *context)
{
    PyObject *type = PyExc_RuntimeError;
    switch (st) {
    case OPTRI_ERR_SIZE:
    case OPTRI_ERR_NONFINITE:
    case OPTRI_ERR_CAMERA:
    case OPTRI_ERR_OPTION:
    case OPTRI_ERR_NULL:
        type = PyExc_ValueError;
        break;
    case OPTRI_ERR_UNSUPPORTED:
        type = PyExc_NotImplementedError;
        break;
    default:
        break;
    }
    PyErr_Format(type, "%s: %s (optri status %d)", context, optri_status_str(st), (int)st);
}

/* The batch over x (N, nv, 2 contiguous float64) for a ready rig, GIL
 * released chunk by chunk: the tuple (X, err_px2, status, iterations,
 * corrected, rig_status), or NULL with an exception. */
static PyObject *run_rig(const optri_rig_t *rig, const optri_options_t *optp, PyArrayObject *x,
                         int method, optri_status_t rst)
{
    const int nv = rig->n_views;
    const size_t n = (size_t)PyArray_DIMS(x)[0];
    PyArrayObject *X = NULL, *err = NULL, *status = NULL, *iters = NULL, *corr = NULL;
    optri_result_t *buf = NULL;
    PyObject *ret = NULL;
    const optri_options_t opt = *optp;
    const npy_intp d1[1] = {(npy_intp)n}, d2[2] = {(npy_intp)n, 3};
    const npy_intp d3[3] = {(npy_intp)n, nv, 2};
    X = (PyArrayObject *)PyArray_SimpleNew(2, d2, NPY_DOUBLE);
    err = (PyArrayObject *)PyArray_SimpleNew(1, d1, NPY_DOUBLE);
    status = (PyArrayObject *)PyArray_SimpleNew(1, d1, NPY_INT32);
    iters = (PyArrayObject *)PyArray_SimpleNew(1, d1, NPY_INT32);
    corr = (PyArrayObject *)PyArray_SimpleNew(3, d3, NPY_DOUBLE);
    buf = PyMem_RawMalloc(CHUNK * sizeof *buf);
    if (!X || !err || !status || !iters || !corr || !buf) {
        if (!PyErr_Occurred())
            PyErr_NoMemory();
        goto done;
    }

    const double(*xin)[2] = (const double(*)[2])PyArray_DATA(x);
    double *Xo = PyArray_DATA(X), *eo = PyArray_DATA(err), *co = PyArray_DATA(corr);
    npy_int32 *so = PyArray_DATA(status), *io = PyArray_DATA(iters);
    /* An empty batch still gets the core's verdict on the request (e.g.
     * optimal with more views than it serves), as a full one would. */
    optri_status_t bst = n ? OPTRI_OK : optri_rig_triangulate_batch(rig, &opt, 0, xin, buf);
    for (size_t i0 = 0; i0 < n && bst == OPTRI_OK; i0 += CHUNK) {
        const size_t m = n - i0 < CHUNK ? n - i0 : CHUNK;
        /* Everything touched without the GIL is owned by this call (x is a
         * private copy or the caller's contiguous float64 array, only read),
         * so no Python object is used while other threads run. */
        Py_BEGIN_ALLOW_THREADS bst =
            optri_rig_triangulate_batch(rig, &opt, m, xin + i0 * (size_t)nv, buf);
        for (size_t i = 0; bst == OPTRI_OK && i < m; ++i) {
            const optri_result_t *r = &buf[i];
            const size_t g = i0 + i;
            Xo[3 * g] = r->X_world[0], Xo[3 * g + 1] = r->X_world[1];
            Xo[3 * g + 2] = r->X_world[2];
            eo[g] = r->err_px2;
            so[g] = (npy_int32)r->status;
            io[g] = (npy_int32)r->iterations;
            for (int k = 0; k < nv; ++k) {
                co[(g * (size_t)nv + (size_t)k) * 2] = r->x_corr_pix[k][0];
                co[(g * (size_t)nv + (size_t)k) * 2 + 1] = r->x_corr_pix[k][1];
            }
        }
        Py_END_ALLOW_THREADS
            /* Between chunks, with the GIL back: Ctrl-C stops a long batch. */
            if (PyErr_CheckSignals() < 0) goto done;
    }
    if (bst != OPTRI_OK) {
        if (bst == OPTRI_ERR_UNSUPPORTED)
            PyErr_Format(PyExc_NotImplementedError,
                         "the %s method does not serve %d views in this version of optri",
                         method == OPTRI_METHOD_OPTIMAL ? "optimal" : "linear", nv);
        else
            raise_status(bst, "triangulate");
        goto done;
    }
    ret = Py_BuildValue("(OOOOOi)", X, err, status, iters, corr, (int)rst);

done:
    PyMem_RawFree(buf);
    Py_XDECREF(X);
    Py_XDECREF(err);
    Py_XDECREF(status);
    Py_XDECREF(iters);
    Py_XDECREF(corr);
    return ret;
}

PyDoc_STRVAR(triangulate_doc,
             "triangulate(Ps, x, method, f0, solver, max_iterations, tol)\n"
             "    -> (X, err_px2, status, iterations, corrected, rig_status)\n"
             "\n"
             "The core's batch call.  Ps: (V, 3, 4) pixel projection matrices, 2 <= V <=\n"
             "MAX_VIEWS.  x: (N, V, 2) pixel points, point i in view k at x[i, k].\n"
             "method: 0 optimal, 1 linear; solver: 0 paper (9x9), 1 normal (6x6), 2 fast.\n"
             "Returns float64 X (N, 3), err_px2 (N,), corrected (N, V, 2), int32\n"
             "status (N,) and iterations (N,), and the status of optri_rig_init()\n"
             "(0, or 3 = degenerate: coincident centres).  Use optri.triangulate().");

static PyObject *core_triangulate(PyObject *self, PyObject *args, PyObject *kwargs)
{
    static char *kwlist[] = {"Ps", "x", "method", "f0", "solver", "max_iterations", "tol", NULL};
    PyObject *Ps_obj, *x_obj;
    int method, solver, max_iterations;
    double f0, tol;
    (void)self;
    if (!PyArg_ParseTupleAndKeywords(args, kwargs, "OOidiid:triangulate", kwlist, &Ps_obj, &x_obj,
                                     &method, &f0, &solver, &max_iterations, &tol))
        return NULL;
    if (method != OPTRI_METHOD_OPTIMAL && method != OPTRI_METHOD_LINEAR) {
        PyErr_Format(PyExc_ValueError, "method must be %d (optimal) or %d (linear), got %d",
                     OPTRI_METHOD_OPTIMAL, OPTRI_METHOD_LINEAR, method);
        return NULL;
    }
    if (solver != OPTRI_SOLVER_PAPER && solver != OPTRI_SOLVER_NORMAL &&
        solver != OPTRI_SOLVER_FAST) {
        PyErr_Format(PyExc_ValueError,
                     "solver must be %d (paper), %d (normal) or %d (fast), got %d",
                     OPTRI_SOLVER_PAPER, OPTRI_SOLVER_NORMAL, OPTRI_SOLVER_FAST, solver);
        return NULL;
    }
    if (max_iterations < 1) {
        PyErr_Format(PyExc_ValueError, "max_iterations must be >= 1, got %d", max_iterations);
        return NULL;
    }
    if (!(tol >= 0.0) || !isfinite(tol)) {
        value_error_double("tol must be finite and >= 0", tol);
        return NULL;
    }

    PyArrayObject *Ps = NULL, *x = NULL;
    PyObject *ret = NULL;

    Ps = as_double(Ps_obj, "Ps", 3);
    if (!Ps)
        goto done;
    const npy_intp *ps = PyArray_DIMS(Ps);
    if (ps[1] != 3 || ps[2] != 4) {
        PyErr_Format(PyExc_ValueError, "Ps: expected shape (V, 3, 4), got (%zd, %zd, %zd)",
                     (Py_ssize_t)ps[0], (Py_ssize_t)ps[1], (Py_ssize_t)ps[2]);
        goto done;
    }
    if (ps[0] < 2 || ps[0] > OPTRI_MAX_VIEWS) {
        PyErr_Format(PyExc_ValueError, "Ps: %zd cameras; optri takes 2 to %d", (Py_ssize_t)ps[0],
                     OPTRI_MAX_VIEWS);
        goto done;
    }
    const int nv = (int)ps[0];
    x = as_double(x_obj, "x", 3);
    if (!x)
        goto done;
    const npy_intp *xs = PyArray_DIMS(x);
    if (xs[1] != nv || xs[2] != 2) {
        PyErr_Format(PyExc_ValueError, "x: expected shape (N, %d, 2), got (%zd, %zd, %zd)", nv,
                     (Py_ssize_t)xs[0], (Py_ssize_t)xs[1], (Py_ssize_t)xs[2]);
        goto done;
    }
    optri_rig_t rig;
    const optri_status_t rst =
        optri_rig_init(&rig, nv, (const double(*)[3][4])PyArray_DATA(Ps), f0);
    if (rst < 0) {
        if ((rst == OPTRI_ERR_NONFINITE || rst == OPTRI_ERR_CAMERA) && rig.bad_camera >= 0)
            PyErr_Format(PyExc_ValueError, "Ps[%d] %s", rig.bad_camera,
                         rst == OPTRI_ERR_NONFINITE
                             ? "holds NaN or Inf"
                             : "is not a camera matrix: its rank is below 3");
        else if (rst == OPTRI_ERR_OPTION)
            value_error_double("f0 must be positive and finite", f0);
        else
            raise_status(rst, "camera set");
        goto done;
    }

    optri_options_t opt = optri_options_default();
    opt.method = (optri_method_t)method;
    opt.solver = (optri_solver_t)solver;
    opt.max_iterations = max_iterations;
    opt.tol = tol;
    ret = run_rig(&rig, &opt, x, method, rst);

done:
    Py_XDECREF(Ps);
    Py_XDECREF(x);
    return ret;
}

PyDoc_STRVAR(correct_doc,
             "correct(F, x, f0) -> (X, err_px2, status, iterations, corrected, 0)\n"
             "\n"
             "Optimal correction of matches for a fundamental matrix alone\n"
             "(optri_rig_init_fundamental).  F: (3, 3) pixel F in the core's convention\n"
             "x0^T F x1 = 0 (the transpose of OpenCV's).  x: (N, 2, 2) pixel points.\n"
             "X is in the projective frame of the canonical pair.  Use\n"
             "optri.correctMatches().");

static PyObject *core_correct(PyObject *self, PyObject *args)
{
    PyObject *F_obj, *x_obj, *ret = NULL;
    double f0;
    (void)self;
    if (!PyArg_ParseTuple(args, "OOd:correct", &F_obj, &x_obj, &f0))
        return NULL;
    PyArrayObject *F = as_double(F_obj, "F", 2), *x = NULL;
    if (!F)
        goto done;
    if (PyArray_DIMS(F)[0] != 3 || PyArray_DIMS(F)[1] != 3) {
        PyErr_Format(PyExc_ValueError, "F: expected shape (3, 3), got (%zd, %zd)",
                     (Py_ssize_t)PyArray_DIMS(F)[0], (Py_ssize_t)PyArray_DIMS(F)[1]);
        goto done;
    }
    x = as_double(x_obj, "x", 3);
    if (!x)
        goto done;
    if (PyArray_DIMS(x)[1] != 2 || PyArray_DIMS(x)[2] != 2) {
        PyErr_Format(PyExc_ValueError, "x: expected shape (N, 2, 2), got (%zd, %zd, %zd)",
                     (Py_ssize_t)PyArray_DIMS(x)[0], (Py_ssize_t)PyArray_DIMS(x)[1],
                     (Py_ssize_t)PyArray_DIMS(x)[2]);
        goto done;
    }
    optri_rig_t rig;
    const optri_status_t rst =
        optri_rig_init_fundamental(&rig, (const double(*)[3])PyArray_DATA(F), f0);
    if (rst != OPTRI_OK) {
        if (rst == OPTRI_ERR_NONFINITE)
            PyErr_SetString(PyExc_ValueError, "F holds NaN or Inf");
        else if (rst == OPTRI_ERR_CAMERA)
            PyErr_SetString(PyExc_ValueError, "F has rank below 2: it is not a fundamental matrix");
        else if (rst == OPTRI_ERR_OPTION)
            value_error_double("f0 must be positive and finite", f0);
        else
            raise_status(rst, "fundamental matrix");
        goto done;
    }
    const optri_options_t opt = optri_options_default();
    ret = run_rig(&rig, &opt, x, OPTRI_METHOD_OPTIMAL, rst);
done:
    Py_XDECREF(F);
    Py_XDECREF(x);
    return ret;
}

PyDoc_STRVAR(
    status_str_doc,
    "status_str(code) -> str\n\nThe core's short name for a status code (optri_status_str).");

static PyObject *core_status_str(PyObject *self, PyObject *arg)
{
    (void)self;
    const long code = PyLong_AsLong(arg);
    if (code == -1 && PyErr_Occurred())
        return NULL;
    return PyUnicode_FromString(optri_status_str((optri_status_t)code));
}

PyDoc_STRVAR(options_default_doc,
             "options_default() -> dict\n\nThe core's default options (optri_options_default).");

static PyObject *core_options_default(PyObject *self, PyObject *unused)
{
    (void)self, (void)unused;
    const optri_options_t o = optri_options_default();
    return Py_BuildValue("{s:i,s:i,s:i,s:d}", "method", (int)o.method, "solver", (int)o.solver,
                         "max_iterations", o.max_iterations, "tol", o.tol);
}

static PyMethodDef core_methods[] = {
    {"triangulate", (PyCFunction)(void (*)(void))core_triangulate, METH_VARARGS | METH_KEYWORDS,
     triangulate_doc},
    {"correct", core_correct, METH_VARARGS, correct_doc},
    {"status_str", core_status_str, METH_O, status_str_doc},
    {"options_default", core_options_default, METH_NOARGS, options_default_doc},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef core_module = {
    PyModuleDef_HEAD_INIT,
    "optri._core",
    "The C layer of optri: the core's batch triangulation, GIL released.",
    -1,
    core_methods,
    NULL,
    NULL,
    NULL,
    NULL};

PyMODINIT_FUNC PyInit__core(void)
{
    import_array();
    PyObject *m = PyModule_Create(&core_module);
    if (!m)
        return NULL;
    if (PyModule_AddIntConstant(m, "MAX_VIEWS", OPTRI_MAX_VIEWS) < 0 ||
        PyModule_AddObject(m, "DEFAULT_F0", PyFloat_FromDouble(OPTRI_DEFAULT_F0)) < 0 ||
        PyModule_AddObject(m, "VERSION",
                           Py_BuildValue("(iii)", OPTRI_VERSION_MAJOR, OPTRI_VERSION_MINOR,
                                         OPTRI_VERSION_PATCH)) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
