#include "random.h"

#include <cmath>

namespace optri_test
{

double Rng::uniform()
{
    return static_cast<double>(gen_() >> 11) * 0x1.0p-53;
}

double Rng::log_uniform(double lo, double hi)
{
    return std::exp(uniform(std::log(lo), std::log(hi)));
}

int Rng::integer(int lo, int hi)
{
    int v = lo + static_cast<int>(uniform() * (hi - lo + 1));
    return v > hi ? hi : v;
}

double Rng::normal()
{
    if (have_spare_) {
        have_spare_ = false;
        return spare_;
    }
    // Box-Muller; 1 - u is in (0, 1], so the log is finite.
    double u = 1.0 - uniform();
    double v = uniform();
    double r = std::sqrt(-2.0 * std::log(u));
    spare_ = r * std::sin(2.0 * M_PI * v);
    have_spare_ = true;
    return r * std::cos(2.0 * M_PI * v);
}

Eigen::Vector3d Rng::unit_vector()
{
    Eigen::Vector3d v(normal(), normal(), normal());
    return v / v.norm();
}

Eigen::Vector3d Rng::in_cube(double h)
{
    return Eigen::Vector3d(uniform(-h, h), uniform(-h, h), uniform(-h, h));
}

} // namespace optri_test
