/*
 * options.cpp -- the public options struct and status names, both read off
 * the core so that the defaults and the words exist in one place only.
 */
#include "arrays.hpp"

#include <sstream>

namespace optri
{

static_assert(static_cast<int>(Method::Optimal) == OPTRI_METHOD_OPTIMAL &&
                  static_cast<int>(Method::Linear) == OPTRI_METHOD_LINEAR,
              "Method mirrors optri_method_t");
static_assert(static_cast<int>(Solver::Paper) == OPTRI_SOLVER_PAPER &&
                  static_cast<int>(Solver::Normal) == OPTRI_SOLVER_NORMAL &&
                  static_cast<int>(Solver::Fast) == OPTRI_SOLVER_FAST,
              "Solver mirrors optri_solver_t");
static_assert(static_cast<int>(Robust::Off) == OPTRI_ROBUST_OFF &&
                  static_cast<int>(Robust::Px) == OPTRI_ROBUST_PX &&
                  static_cast<int>(Robust::Chi2) == OPTRI_ROBUST_CHI2,
              "Robust mirrors optri_robust_t");

TriangulationOptions::TriangulationOptions()
{
    const optri_options_t d = optri_options_default();
    method = static_cast<Method>(d.method);
    solver = static_cast<Solver>(d.solver);
    maxIterations = d.max_iterations;
    tol = d.tol;
    f0 = OPTRI_DEFAULT_F0;
    threads = d.n_threads;
    robust = static_cast<Robust>(d.robust);
    robustPx = d.robust_px;
    confidence = d.confidence;
    maxRejected = d.max_rejected;
    minAngleDeg = d.min_angle_deg;
}

std::string statusName(int status)
{
    return optri_status_str(static_cast<optri_status_t>(status));
}

namespace detail
{

optri_options_t coreOptions(const TriangulationOptions &options, const char *fn)
{
    optri_options_t o = optri_options_default();
    o.method = static_cast<optri_method_t>(options.method);
    o.solver = static_cast<optri_solver_t>(options.solver);
    o.max_iterations = options.maxIterations;
    o.tol = options.tol;
    o.n_threads = options.threads;
    o.robust = static_cast<optri_robust_t>(options.robust);
    o.robust_px = options.robustPx;
    o.confidence = options.confidence;
    o.max_rejected = options.maxRejected;
    o.min_angle_deg = options.minAngleDeg;
    // The core's check and rule; only the spelling of the field is ours.
    const optri_option_t bad = optri_options_check(&o);
    if (bad != OPTRI_OPTION_NONE) {
        std::ostringstream s;
        s << fn << ": options.";
        switch (bad) {
        case OPTRI_OPTION_METHOD:
            s << "method " << optri_option_rule(bad) << " (got " << static_cast<int>(o.method);
            break;
        case OPTRI_OPTION_SOLVER:
            s << "solver " << optri_option_rule(bad) << " (got " << static_cast<int>(o.solver);
            break;
        case OPTRI_OPTION_MAX_ITERATIONS:
            s << "maxIterations " << optri_option_rule(bad) << " (got " << o.max_iterations;
            break;
        case OPTRI_OPTION_TOL:
            s << "tol " << optri_option_rule(bad) << " (got " << o.tol;
            break;
        case OPTRI_OPTION_N_THREADS:
            s << "threads " << optri_option_rule(bad) << " (got " << o.n_threads;
            break;
        case OPTRI_OPTION_ROBUST:
            s << "robust " << optri_option_rule(bad) << " (got " << static_cast<int>(o.robust);
            break;
        case OPTRI_OPTION_ROBUST_PX:
            s << "robustPx " << optri_option_rule(bad) << " (got " << o.robust_px;
            break;
        case OPTRI_OPTION_CONFIDENCE:
            s << "confidence " << optri_option_rule(bad) << " (got " << o.confidence;
            break;
        case OPTRI_OPTION_MAX_REJECTED:
            s << "maxRejected " << optri_option_rule(bad) << " (got " << o.max_rejected;
            break;
        case OPTRI_OPTION_MIN_ANGLE_DEG:
            s << "minAngleDeg " << optri_option_rule(bad) << " (got " << o.min_angle_deg;
            break;
        default:
            s << optri_option_name(bad) << " " << optri_option_rule(bad) << " (got ?";
            break;
        }
        s << ")";
        CV_Error(cv::Error::StsOutOfRange, s.str());
    }
    return o;
}

} // namespace detail
} // namespace optri
