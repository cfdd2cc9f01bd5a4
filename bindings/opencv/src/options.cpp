/*
 * options.cpp -- the public options struct and status names, both read off
 * the core so that the defaults and the words exist in one place only.
 */
#include "arrays.hpp"

namespace optri
{

static_assert(static_cast<int>(Method::Optimal) == OPTRI_METHOD_OPTIMAL &&
                  static_cast<int>(Method::Linear) == OPTRI_METHOD_LINEAR,
              "Method mirrors optri_method_t");
static_assert(static_cast<int>(Solver::Paper) == OPTRI_SOLVER_PAPER &&
                  static_cast<int>(Solver::Normal) == OPTRI_SOLVER_NORMAL &&
                  static_cast<int>(Solver::Fast) == OPTRI_SOLVER_FAST,
              "Solver mirrors optri_solver_t");

TriangulationOptions::TriangulationOptions()
{
    const optri_options_t d = optri_options_default();
    method = static_cast<Method>(d.method);
    solver = static_cast<Solver>(d.solver);
    maxIterations = d.max_iterations;
    tol = d.tol;
    f0 = OPTRI_DEFAULT_F0;
    threads = d.n_threads;
}

std::string statusName(int status)
{
    return optri_status_str(static_cast<optri_status_t>(status));
}

namespace detail
{

optri_options_t coreOptions(const TriangulationOptions &options)
{
    optri_options_t o = optri_options_default();
    o.method = static_cast<optri_method_t>(options.method);
    o.solver = static_cast<optri_solver_t>(options.solver);
    o.max_iterations = options.maxIterations;
    o.tol = options.tol;
    o.n_threads = options.threads;
    return o;
}

} // namespace detail
} // namespace optri
