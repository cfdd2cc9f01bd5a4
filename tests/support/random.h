/*
 * random.h -- a seeded, portable random generator for the tests.
 *
 * std::normal_distribution is implementation-defined, so a seed would give
 * different numbers with another standard library.  Here everything is
 * derived from std::mt19937_64 (whose output the standard fixes) by hand:
 * uniforms from the top 53 bits, normals by Box-Muller.
 */
#ifndef OPTRI_TEST_RANDOM_H
#define OPTRI_TEST_RANDOM_H

#include <cstdint>
#include <random>

#include <Eigen/Dense>

namespace optri_test
{

class Rng
{
  public:
    explicit Rng(std::uint64_t seed) : gen_(seed) {}

    /* Uniform on [0, 1). */
    double uniform();
    /* Uniform on [lo, hi). */
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    /* exp of a uniform on [log lo, log hi): every decade equally likely. */
    double log_uniform(double lo, double hi);
    /* Integer uniform on lo .. hi inclusive. */
    int integer(int lo, int hi);
    /* Standard normal. */
    double normal();
    /* Uniform on the unit sphere. */
    Eigen::Vector3d unit_vector();
    /* Uniform in the cube [-h, h]^3. */
    Eigen::Vector3d in_cube(double h);

  private:
    std::mt19937_64 gen_;
    bool have_spare_ = false;
    double spare_ = 0.0;
};

} // namespace optri_test

#endif
