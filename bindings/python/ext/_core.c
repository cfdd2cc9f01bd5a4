/*
 * _core.c -- optri._core, the C layer of the Python package.
 *
 * Thin on purpose: it turns numpy arrays into the core's types, checks
 * shapes with messages that name the argument, calls optri_rig_init() and
 * optri_rig_triangulate_points() with the GIL released, and maps status codes
 * to exceptions.  There is no geometry here, and no rule of the core's is
 * restated: the option ranges are optri_options_check()'s, the views and
 * rigs a method serves optri_rig_supports()'s; only the spelling of the
 * names in the messages is Python's.  The cv2-compatible argument handling
 * (input forms, the dtype policy) is one level up, in Python
 * (optri/_cv2.py), where it reads best; this layer still checks everything
 * it relies on, so that no input from Python can crash it.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include <limits.h>
#include <math.h>
#include <string.h>

#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include "optri/optri.h"
#include "optri/status.h"

/* The core writes CHUNK points at a time straight into the numpy outputs
 * (the lean batch call): large enough that the per-call overhead of the
 * core and the GIL hand-over between chunks do not show, small enough that
 * Ctrl-C between chunks answers at once. */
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

/* The Python spelling of a field of optri_options_t (the rest of the
 * message, the rule, is the core's). */
static const char *option_name(optri_option_t f)
{
    return f == OPTRI_OPTION_N_THREADS        ? "threads"
           : f == OPTRI_OPTION_SIGMA_PX       ? "sigma"
           : f == OPTRI_OPTION_ROBUST_PX      ? "robust"
           : f == OPTRI_OPTION_MIN_ANGLE_DEG ? "min_angle"
                                              : optri_option_name(f);
}

/* ValueError "<name> <the core's rule>, got <repr(value)>". */
static void option_error(optri_option_t f, PyObject *value)
{
    PyErr_Format(PyExc_ValueError, "%s %s, got %R", option_name(f), optri_option_rule(f), value);
}

/* A Python int into an int field of the options.  One that does not fit a
 * C int is out of the core's range too: it is stored as the nearest int
 * beyond the range, so that optri_options_check() names the field.  0 and
 * an exception for what is not an int at all. */
static int int_option(PyObject *obj, const char *name, int *out)
{
    if (!PyLong_Check(obj) || PyBool_Check(obj)) {
        PyErr_Format(PyExc_TypeError, "%s must be an int, got %.100s", name, Py_TYPE(obj)->tp_name);
        return 0;
    }
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(obj, &overflow);
    if (v == -1 && PyErr_Occurred())
        return 0;
    if (overflow > 0 || v > INT_MAX)
        *out = INT_MAX;
    else if (overflow < 0 || v < INT_MIN)
        *out = INT_MIN;
    else
        *out = (int)v;
    return 1;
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

/* optri_status_t (an enum of small values) and int are 32-bit: the core's
 * lean batch writes them straight into int32 arrays. */
typedef char status_is_int32[sizeof(optri_status_t) == sizeof(npy_int32) ? 1 : -1];
typedef char int_is_int32[sizeof(int) == sizeof(npy_int32) ? 1 : -1];

/* The batch over x (N, nv, 2 contiguous float64) for a rig the core serves
 * with opt (optri_rig_supports() == OPTRI_OK), GIL released chunk by chunk:
 * the tuple (X, X_h, err_px2, status, iterations, corrected, method, views,
 * covariance, sigma, angle_deg) -- covariance and sigma None unless
 * want_cov -- or NULL with an
 * exception.  A (NaN, NaN) pair in x is a view the point lacks. */
static PyObject *run_rig(const optri_rig_t *rig, const optri_options_t *optp, PyArrayObject *x,
                         int want_cov)
{
    const int nv = rig->n_views;
    const size_t n = (size_t)PyArray_DIMS(x)[0];
    PyArrayObject *X = NULL, *Xh = NULL, *err = NULL, *status = NULL, *iters = NULL, *corr = NULL;
    PyArrayObject *views = NULL, *rejected = NULL, *cov = NULL, *sig = NULL, *angle = NULL;
    PyObject *ret = NULL;
    const optri_options_t opt = *optp;
    const npy_intp d1[1] = {(npy_intp)n}, d2[2] = {(npy_intp)n, 3}, d4[2] = {(npy_intp)n, 4};
    const npy_intp d3[3] = {(npy_intp)n, nv, 2}, d33[3] = {(npy_intp)n, 3, 3};
    X = (PyArrayObject *)PyArray_SimpleNew(2, d2, NPY_DOUBLE);
    Xh = (PyArrayObject *)PyArray_SimpleNew(2, d4, NPY_DOUBLE);
    err = (PyArrayObject *)PyArray_SimpleNew(1, d1, NPY_DOUBLE);
    /* The core writes statuses and iterations in place: optri_status_t and
     * int have the size of npy_int32 (checked at compile time, above). */
    status = (PyArrayObject *)PyArray_SimpleNew(1, d1, NPY_INT32);
    iters = (PyArrayObject *)PyArray_SimpleNew(1, d1, NPY_INT32);
    corr = (PyArrayObject *)PyArray_SimpleNew(3, d3, NPY_DOUBLE);
    views = (PyArrayObject *)PyArray_SimpleNew(1, d1, NPY_UINT32);
    rejected = (PyArrayObject *)PyArray_SimpleNew(1, d1, NPY_UINT32);
    angle = (PyArrayObject *)PyArray_SimpleNew(1, d1, NPY_DOUBLE);
    if (want_cov) {
        cov = (PyArrayObject *)PyArray_SimpleNew(3, d33, NPY_DOUBLE);
        sig = (PyArrayObject *)PyArray_SimpleNew(1, d1, NPY_DOUBLE);
    }
    if (!X || !Xh || !err || !status || !iters || !corr || !views || !rejected || !angle ||
        (want_cov && (!cov || !sig))) {
        if (!PyErr_Occurred())
            PyErr_NoMemory();
        goto done;
    }

    const double(*xin)[2] = (const double(*)[2])PyArray_DATA(x);
    optri_status_t bst = OPTRI_OK;
    for (size_t i0 = 0; i0 < n && bst == OPTRI_OK; i0 += CHUNK) {
        const size_t m = n - i0 < CHUNK ? n - i0 : CHUNK;
        optri_points_out_t out;
        memset(&out, 0, sizeof out);
        out.X_world = (double(*)[3])PyArray_DATA(X) + i0;
        out.X_h = (double(*)[4])PyArray_DATA(Xh) + i0;
        out.err_px2 = (double *)PyArray_DATA(err) + i0;
        out.status = (optri_status_t *)PyArray_DATA(status) + i0;
        out.iterations = (int *)PyArray_DATA(iters) + i0;
        out.x_corr_pix = (double(*)[2])PyArray_DATA(corr) + i0 * (size_t)nv;
        out.views = (uint32_t *)PyArray_DATA(views) + i0;
        out.rejected = (uint32_t *)PyArray_DATA(rejected) + i0;
        out.angle_deg = (double *)PyArray_DATA(angle) + i0;
        if (want_cov) {
            out.covariance = (double(*)[3][3])PyArray_DATA(cov) + i0;
            out.sigma_px = (double *)PyArray_DATA(sig) + i0;
        }
        /* Everything touched without the GIL is owned by this call (x is a
         * private copy or the caller's contiguous float64 array, only read;
         * the outputs are new arrays no one else holds yet), so no Python
         * object is used while other threads run. */
        Py_BEGIN_ALLOW_THREADS
            bst = optri_rig_triangulate_points(rig, &opt, m, xin + i0 * (size_t)nv, NULL, &out);
        Py_END_ALLOW_THREADS
        /* Between chunks, with the GIL back: Ctrl-C stops a long batch. */
        if (PyErr_CheckSignals() < 0)
            goto done;
    }
    if (bst != OPTRI_OK) {
        raise_status(bst, "triangulate");
        goto done;
    }
    ret = Py_BuildValue("(OOOOOOiOOOOO)", X, Xh, err, status, iters, corr, (int)opt.method, views,
                        want_cov ? (PyObject *)cov : Py_None, want_cov ? (PyObject *)sig : Py_None,
                        rejected, angle);

done:
    Py_XDECREF(X);
    Py_XDECREF(Xh);
    Py_XDECREF(err);
    Py_XDECREF(status);
    Py_XDECREF(iters);
    Py_XDECREF(corr);
    Py_XDECREF(views);
    Py_XDECREF(rejected);
    Py_XDECREF(cov);
    Py_XDECREF(sig);
    Py_XDECREF(angle);
    return ret;
}

/* The camera name for messages: names[k] when given (a sequence of str),
 * else "Ps[k]".  A new reference, or NULL with an exception. */
static PyObject *camera_name(PyObject *names, int k)
{
    if (names && names != Py_None) {
        PyObject *nm = PySequence_GetItem(names, k);
        if (nm && !PyUnicode_Check(nm)) {
            Py_DECREF(nm);
            PyErr_SetString(PyExc_TypeError, "names must be a sequence of str");
            return NULL;
        }
        return nm;
    }
    return PyUnicode_FromFormat("Ps[%d]", k);
}

/* The exception for a camera set the core refused, or does not serve with
 * the method (optri_rig_init(), optri_rig_supports()). */
static void raise_rig(const optri_rig_t *rig, optri_status_t st, optri_method_t method,
                      PyObject *names)
{
    if ((st == OPTRI_ERR_NONFINITE || st == OPTRI_ERR_CAMERA) && rig->bad_camera >= 0) {
        PyObject *nm = camera_name(names, rig->bad_camera);
        if (!nm)
            return;
        PyErr_Format(PyExc_ValueError, "%U %s", nm,
                     st == OPTRI_ERR_NONFINITE ? "holds NaN or Inf"
                                               : "is not a camera matrix: its rank is below 3");
        Py_DECREF(nm);
    } else if (st == OPTRI_DEGENERATE) {
        PyErr_SetString(PyExc_ValueError,
                        /* Which rule the core applied: all centres are one, or a
                         * two- or three-view optimal rig has a shared one. */
                        rig->n_centres >= 2
                            ? "two camera centres coincide, so the optimal method with two or "
                              "three views determines no 3-D point (method='linear', or a "
                              "fourth view, needs only two distinct centres)"
                            : "all camera centres coincide, so no 3-D point is determined (the "
                              "matrices differ only by a homography)");
    } else if (st == OPTRI_ERR_UNSUPPORTED) {
        PyErr_Format(PyExc_NotImplementedError, "the %s method serves 2 to %d views, not %d",
                     method == OPTRI_METHOD_OPTIMAL ? "optimal" : "linear",
                     optri_method_max_views(method), rig->n_views);
    } else {
        raise_status(st, "camera set");
    }
}

PyDoc_STRVAR(triangulate_doc,
             "triangulate(Ps, x, method, f0, solver, max_iterations, tol, threads,\n"
             "            names=None, fallback=False, covariance=False, sigma=0.0,\n"
             "            min_angle=0.0)\n"
             "    -> (X, X_h, err_px2, status, iterations, corrected, method, views,\n"
             "        covariance, sigma, angle_deg)\n"
             "\n"
             "The core's batch call.  Ps: (V, 3, 4) pixel projection matrices, 2 <= V <=\n"
             "MAX_VIEWS.  x: (N, V, 2) pixel points, point i in view k at x[i, k]; a\n"
             "(NaN, NaN) pair is a view the point lacks (a point needs two views).\n"
             "method: 0 optimal, 1 linear; solver: 0 paper (9x9), 1 normal (6x6), 2 fast;\n"
             "threads: 0 = one per CPU.  Option ranges are the core's\n"
             "(optri_options_check): ValueError names the field.  names: the cameras'\n"
             "names for messages (default Ps[k]).  fallback: use the linear method where\n"
             "the core's optimal method does not serve V views (optri_rig_supports).\n"
             "A rig that determines no point by the method raises ValueError.\n"
             "covariance: also the first-order covariance of each point (N, 3, 3) and\n"
             "the sigma it used (N,): sigma (pixels) when > 0, else each point's\n"
             "sqrt(err_px2 / (2n - 3)); otherwise both are None.\n"
             "Returns float64 X (N, 3), X_h (N, 4) (unit norm, w >= 0), err_px2 (N,),\n"
             "corrected (N, V, 2; NaN for missing views), int32 status (N,) and\n"
             "iterations (N,), the method used, uint32 views (N,: bit k set when view k\n"
             "was used), covariance, sigma, uint32 rejected (N,: the views the outlier\n"
             "rule robust (0 off, 1 px, 2 chi2; robust_px, confidence, max_rejected)\n"
             "left out), float64 angle_deg (N,: the triangulation angle, degrees).\n"
             "Use optri.triangulate().");

static PyObject *core_triangulate(PyObject *self, PyObject *args, PyObject *kwargs)
{
    static char *kwlist[] = {"Ps",  "x",       "method", "f0",       "solver",     "max_iterations",
                             "tol", "threads", "names",  "fallback", "covariance", "sigma",
                             "robust", "robust_px", "confidence", "max_rejected",
                             "min_angle", NULL};
    PyObject *Ps_obj, *x_obj, *method_obj, *solver_obj, *iter_obj, *threads_obj;
    PyObject *f0_obj, *names = Py_None, *sigma_obj = NULL, *angle_obj = NULL;
    PyObject *robust_obj = NULL, *robust_px_obj = NULL, *confidence_obj = NULL,
             *max_rejected_obj = NULL;
    int fallback = 0, want_cov = 0;
    double tol;
    (void)self;
    if (!PyArg_ParseTupleAndKeywords(args, kwargs, "OOOOOOdO|OppOOOOOO:triangulate", kwlist,
                                     &Ps_obj, &x_obj, &method_obj, &f0_obj, &solver_obj, &iter_obj,
                                     &tol, &threads_obj, &names, &fallback, &want_cov, &sigma_obj,
                                     &robust_obj, &robust_px_obj, &confidence_obj,
                                     &max_rejected_obj, &angle_obj))
        return NULL;
    /* The options, range-checked by the core. */
    optri_options_t opt = optri_options_default();
    int method, solver;
    if (!int_option(method_obj, "method", &method) || !int_option(solver_obj, "solver", &solver) ||
        !int_option(iter_obj, "max_iterations", &opt.max_iterations) ||
        !int_option(threads_obj, "threads", &opt.n_threads))
        return NULL;
    /* Out-of-enum ints are stored as values that cannot be a member. */
    opt.method = method == OPTRI_METHOD_OPTIMAL || method == OPTRI_METHOD_LINEAR
                     ? (optri_method_t)method
                     : (optri_method_t)-1;
    opt.solver =
        solver >= 0 && solver <= OPTRI_SOLVER_FAST ? (optri_solver_t)solver : (optri_solver_t)-1;
    opt.tol = tol;
    if (sigma_obj) {
        opt.sigma_px = PyFloat_AsDouble(sigma_obj);
        if (opt.sigma_px == -1.0 && PyErr_Occurred())
            return NULL;
    }
    /* The outlier rule (robust.c): its mode, pixels, confidence, bound. */
    int robust = OPTRI_ROBUST_OFF;
    if (robust_obj && !int_option(robust_obj, "robust", &robust))
        return NULL;
    opt.robust = robust >= OPTRI_ROBUST_OFF && robust <= OPTRI_ROBUST_CHI2 ? (optri_robust_t)robust
                                                                          : (optri_robust_t)-1;
    if (robust_px_obj) {
        opt.robust_px = PyFloat_AsDouble(robust_px_obj);
        if (opt.robust_px == -1.0 && PyErr_Occurred())
            return NULL;
    }
    if (confidence_obj) {
        opt.confidence = PyFloat_AsDouble(confidence_obj);
        if (opt.confidence == -1.0 && PyErr_Occurred())
            return NULL;
    }
    if (max_rejected_obj && !int_option(max_rejected_obj, "max_rejected", &opt.max_rejected))
        return NULL;
    if (angle_obj) {
        opt.min_angle_deg = PyFloat_AsDouble(angle_obj);
        if (opt.min_angle_deg == -1.0 && PyErr_Occurred())
            return NULL;
    }
    const optri_option_t bad = optri_options_check(&opt);
    if (bad != OPTRI_OPTION_NONE) {
        PyObject *v = bad == OPTRI_OPTION_METHOD           ? method_obj
                      : bad == OPTRI_OPTION_SOLVER         ? solver_obj
                      : bad == OPTRI_OPTION_MAX_ITERATIONS ? iter_obj
                      : bad == OPTRI_OPTION_N_THREADS      ? threads_obj
                      : bad == OPTRI_OPTION_SIGMA_PX       ? sigma_obj
                      : bad == OPTRI_OPTION_ROBUST         ? robust_obj
                      : bad == OPTRI_OPTION_ROBUST_PX      ? robust_px_obj
                      : bad == OPTRI_OPTION_CONFIDENCE     ? confidence_obj
                      : bad == OPTRI_OPTION_MAX_REJECTED   ? max_rejected_obj
                      : bad == OPTRI_OPTION_MIN_ANGLE_DEG  ? angle_obj
                                                           : NULL;
        PyObject *tol_obj = v ? NULL : PyFloat_FromDouble(tol);
        if (!v && !tol_obj)
            return NULL;
        if (bad == OPTRI_OPTION_ROBUST_PX && opt.robust == OPTRI_ROBUST_CHI2)
            /* The same field, given as robust_sigma. */
            PyErr_Format(PyExc_ValueError, "robust_sigma %s, got %R", optri_option_rule(bad), v);
        else
            option_error(bad, v ? v : tol_obj);
        Py_XDECREF(tol_obj);
        return NULL;
    }
    const double f0 = PyFloat_AsDouble(f0_obj);
    if (f0 == -1.0 && PyErr_Occurred())
        return NULL;
    if (optri_f0_check(f0) != OPTRI_OPTION_NONE) {
        option_error(OPTRI_OPTION_F0, f0_obj);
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
        PyErr_Format(PyExc_ValueError, "Ps: %zd cameras; a rig holds 2 to %d (MAX_VIEWS)",
                     (Py_ssize_t)ps[0], OPTRI_MAX_VIEWS);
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
    optri_status_t st = optri_rig_init(&rig, nv, (const double(*)[3][4])PyArray_DATA(Ps), f0);
    if (st >= 0) {
        st = optri_rig_supports(&rig, opt.method);
        if (st == OPTRI_ERR_UNSUPPORTED && fallback) {
            /* Documented: view counts the optimal method does not serve get
             * the linear method, and the result says so. */
            opt.method = OPTRI_METHOD_LINEAR;
            st = optri_rig_supports(&rig, opt.method);
        }
    }
    if (st != OPTRI_OK) {
        raise_rig(&rig, st, opt.method, names);
        goto done;
    }
    ret = run_rig(&rig, &opt, x, want_cov);

done:
    Py_XDECREF(Ps);
    Py_XDECREF(x);
    return ret;
}

PyDoc_STRVAR(correct_doc,
             "correct(F, x, f0) -> (X, X_h, err_px2, status, iterations, corrected, 0,\n"
             "                      views, None, None, angle_deg)\n"
             "\n"
             "Optimal correction of matches for a fundamental matrix alone\n"
             "(optri_rig_init_fundamental).  F: (3, 3) pixel F in the core's convention\n"
             "x0^T F x1 = 0 (the transpose of OpenCV's).  x: (N, 2, 2) pixel points.\n"
             "X is in the projective frame of the canonical pair.  Use\n"
             "optri.correctMatches().");

static PyObject *core_correct(PyObject *self, PyObject *args)
{
    PyObject *F_obj, *x_obj, *f0_obj, *ret = NULL;
    (void)self;
    if (!PyArg_ParseTuple(args, "OOO:correct", &F_obj, &x_obj, &f0_obj))
        return NULL;
    const double f0 = PyFloat_AsDouble(f0_obj);
    if (f0 == -1.0 && PyErr_Occurred())
        return NULL;
    if (optri_f0_check(f0) != OPTRI_OPTION_NONE) {
        option_error(OPTRI_OPTION_F0, f0_obj);
        return NULL;
    }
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
    optri_status_t st = optri_rig_init_fundamental(&rig, (const double(*)[3])PyArray_DATA(F), f0);
    if (st >= 0)
        st = optri_rig_supports(&rig, OPTRI_METHOD_OPTIMAL);
    if (st != OPTRI_OK) {
        if (st == OPTRI_ERR_NONFINITE)
            PyErr_SetString(PyExc_ValueError, "F holds NaN or Inf");
        else if (st == OPTRI_ERR_CAMERA)
            PyErr_SetString(PyExc_ValueError, "F has rank below 2: it is not a fundamental matrix");
        else
            raise_status(st, "fundamental matrix");
        goto done;
    }
    const optri_options_t opt = optri_options_default();
    ret = run_rig(&rig, &opt, x, 0);
done:
    Py_XDECREF(F);
    Py_XDECREF(x);
    return ret;
}

PyDoc_STRVAR(option_rule_doc,
             "option_rule(name) -> str\n\nThe core's rule for an option, e.g.\n"
             "option_rule('max_iterations') -> 'must be a whole number from 1 to 100000'\n"
             "(optri_option_rule); names as in triangulate() ('threads', 'f0', ...).");

static PyObject *core_option_rule(PyObject *self, PyObject *arg)
{
    (void)self;
    const char *name = PyUnicode_AsUTF8(arg);
    if (!name)
        return NULL;
    for (int f = OPTRI_OPTION_METHOD; f <= OPTRI_OPTION_MAX_REJECTED; ++f)
        if (strcmp(name, option_name((optri_option_t)f)) == 0)
            return PyUnicode_FromString(optri_option_rule((optri_option_t)f));
    PyErr_Format(PyExc_KeyError, "%R is not an option", arg);
    return NULL;
}

PyDoc_STRVAR(method_max_views_doc,
             "method_max_views(method) -> int\n\nThe largest view count the method (0 optimal, "
             "1 linear) serves\n(optri_method_max_views); 0 for another value.");

static PyObject *core_method_max_views(PyObject *self, PyObject *arg)
{
    (void)self;
    const long m = PyLong_AsLong(arg);
    if (m == -1 && PyErr_Occurred())
        return NULL;
    const optri_method_t method = m == OPTRI_METHOD_OPTIMAL || m == OPTRI_METHOD_LINEAR
                                      ? (optri_method_t)m
                                      : (optri_method_t)-1;
    return PyLong_FromLong(optri_method_max_views(method));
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
    return Py_BuildValue("{s:i,s:i,s:i,s:d,s:i,s:d,s:i}", "method", (int)o.method, "solver",
                         (int)o.solver, "max_iterations", o.max_iterations, "tol", o.tol,
                         "threads", o.n_threads, "confidence", o.confidence, "max_rejected",
                         o.max_rejected);
}

static PyMethodDef core_methods[] = {
    {"triangulate", (PyCFunction)(void (*)(void))core_triangulate, METH_VARARGS | METH_KEYWORDS,
     triangulate_doc},
    {"correct", core_correct, METH_VARARGS, correct_doc},
    {"option_rule", core_option_rule, METH_O, option_rule_doc},
    {"method_max_views", core_method_max_views, METH_O, method_max_views_doc},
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
        PyModule_AddObject(m, "SIGMA_MIN", PyFloat_FromDouble(OPTRI_SIGMA_MIN)) < 0 ||
        PyModule_AddObject(m, "SIGMA_MAX", PyFloat_FromDouble(OPTRI_SIGMA_MAX)) < 0 ||
        PyModule_AddObject(m, "VERSION",
                           Py_BuildValue("(iii)", OPTRI_VERSION_MAJOR, OPTRI_VERSION_MINOR,
                                         OPTRI_VERSION_PATCH)) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
