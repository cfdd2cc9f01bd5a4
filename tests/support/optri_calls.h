/*
 * optri_calls.h -- converting the Eigen-side test data into optri's C
 * arrays and calling the library.  This is the only support header that
 * touches optri; the oracles never include it.
 */
#ifndef OPTRI_TEST_OPTRI_CALLS_H
#define OPTRI_TEST_OPTRI_CALLS_H

#include <vector>

#include "camera.h"
#include "optri/optri.h"

namespace optri_test
{

/* optri_rig_init() on Eigen matrices; the status in *st. */
inline optri_rig_t make_rig(const std::vector<Mat34> &P, double f0, optri_status_t *st)
{
    double Pa[OPTRI_MAX_VIEWS][3][4];
    to_array(P, Pa);
    optri_rig_t rig;
    *st = optri_rig_init(&rig, static_cast<int>(P.size()), Pa, f0);
    return rig;
}

/* optri_rig_triangulate() on Eigen points. */
inline optri_result_t triangulate(const optri_rig_t &rig, const optri_options_t &opt,
                                  const Points2 &x)
{
    double xa[OPTRI_MAX_VIEWS][2];
    to_array(x, xa);
    optri_result_t res;
    optri_rig_triangulate(&rig, &opt, xa, &res);
    return res;
}

/* The defaults with another method (and the default solver). */
inline optri_options_t options(optri_method_t method)
{
    optri_options_t o = optri_options_default();
    o.method = method;
    return o;
}

/* The defaults with another method and solver. */
inline optri_options_t options(optri_method_t method, optri_solver_t solver)
{
    optri_options_t o = options(method);
    o.solver = solver;
    return o;
}

/* Every solver of optri.h, for tests that must hold for each. */
const optri_solver_t kSolvers[] = {OPTRI_SOLVER_PAPER, OPTRI_SOLVER_NORMAL, OPTRI_SOLVER_FAST};
const int kSolverCount = 3;

inline const char *solver_name(optri_solver_t s)
{
    switch (s) {
    case OPTRI_SOLVER_PAPER:
        return "paper";
    case OPTRI_SOLVER_NORMAL:
        return "normal";
    case OPTRI_SOLVER_FAST:
        return "fast";
    }
    return "?";
}

/* Pixels in the rig's normalised units (x / f0), as its internal solvers
 * take them with rig.P. */
inline void normalised_points(const optri_rig_t &rig, const Points2 &x, double out[][2])
{
    for (size_t k = 0; k < x.size(); ++k)
        out[k][0] = x[k].x() / rig.f0, out[k][1] = x[k].y() / rig.f0;
}

inline Eigen::Vector3d result_point(const optri_result_t &r)
{
    return Eigen::Vector3d(r.X_world[0], r.X_world[1], r.X_world[2]);
}

inline Eigen::Vector2d corrected_point(const optri_result_t &r, int k)
{
    return Eigen::Vector2d(r.x_corr_pix[k][0], r.x_corr_pix[k][1]);
}

} // namespace optri_test

#endif
