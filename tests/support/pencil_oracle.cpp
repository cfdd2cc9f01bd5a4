#include "pencil_oracle.h"

#include <cmath>
#include <limits>
#include <vector>

namespace optri_test
{

namespace
{

struct Pencil {
    Mat34 P[2];           // f0-normalised cameras, rows scaled to unit Frobenius norm
    Mat34 Pinv[2];        // (P^T)^+: the image line of a plane through the centre
    Eigen::Vector4d u, v; // orthonormal basis of the planes through both centres
    Eigen::Vector3d x[2]; // the observations, homogeneous and normalised

    // The image line of the plane pi in view k: the l with P^T l = pi (pi
    // contains the centre, so it is in the range of P^T).
    Eigen::Vector3d line(int k, const Eigen::Vector4d &pi) const { return Pinv[k] * pi; }

    double cost(double th, Eigen::Vector3d l[2]) const
    {
        const Eigen::Vector4d pi = std::cos(th) * u + std::sin(th) * v;
        double E = 0.0;
        for (int k = 0; k < 2; ++k) {
            l[k] = line(k, pi);
            const double n = l[k].head<2>().squaredNorm(), d = l[k].dot(x[k]);
            if (!(n > 0.0))
                return std::numeric_limits<double>::infinity();
            E += d * d / n;
        }
        return E;
    }
    double cost(double th) const
    {
        Eigen::Vector3d l[2];
        return cost(th, l);
    }
};

} // namespace

PencilResult pencil_oracle(const Mat34 &P0, const Mat34 &P1, const Eigen::Vector2d &x0,
                           const Eigen::Vector2d &x1, double f0)
{
    Pencil p;
    p.P[0] = normalised_camera(P0, f0);
    p.P[1] = normalised_camera(P1, f0);
    Eigen::Matrix<double, 2, 4> C;
    for (int k = 0; k < 2; ++k) {
        p.P[k] /= p.P[k].norm();
        C.row(k) = camera_centre_h(p.P[k]).transpose();
        // The least-squares inverse of P^T (full column rank), by QR.
        const Eigen::Matrix<double, 4, 3> Pt = p.P[k].transpose();
        p.Pinv[k] = Pt.colPivHouseholderQr().solve(Eigen::Matrix4d::Identity());
    }
    Eigen::JacobiSVD<Eigen::Matrix<double, 2, 4>> svd(C, Eigen::ComputeFullV);
    p.u = svd.matrixV().col(2);
    p.v = svd.matrixV().col(3);
    p.x[0] = Eigen::Vector3d(x0(0) / f0, x0(1) / f0, 1.0);
    p.x[1] = Eigen::Vector3d(x1(0) / f0, x1(1) / f0, 1.0);

    const int N = 4000;
    const double h = M_PI / N, g = 0.5 * (3.0 - std::sqrt(5.0));
    std::vector<double> c(N + 2);
    for (int i = 0; i < N + 2; ++i)
        c[i] = p.cost((i - 1) * h);
    double best = std::numeric_limits<double>::infinity(), best_th = 0.0;
    for (int i = 1; i <= N; ++i) {
        if (!(c[i] <= c[i - 1] && c[i] <= c[i + 1]))
            continue;
        double lo = (i - 2) * h, hi = i * h;
        double m1 = lo + g * (hi - lo), m2 = hi - g * (hi - lo);
        double c1 = p.cost(m1), c2 = p.cost(m2);
        while (hi - lo > 1e-16) {
            if (c1 < c2) {
                hi = m2, m2 = m1, c2 = c1;
                m1 = lo + g * (hi - lo), c1 = p.cost(m1);
            } else {
                lo = m1, m1 = m2, c1 = c2;
                m2 = hi - g * (hi - lo), c2 = p.cost(m2);
            }
            if (!(m1 > lo && m2 < hi && m1 <= m2))
                break; // no representable interior point left
        }
        const double th = c1 < c2 ? m1 : m2, cth = std::fmin(c1, c2);
        if (cth < best)
            best = cth, best_th = th;
    }
    Eigen::Vector3d l[2];
    p.cost(best_th, l);
    Eigen::Vector2d xh[2];
    for (int k = 0; k < 2; ++k)
        xh[k] =
            (p.x[k].head<2>() - l[k].dot(p.x[k]) / l[k].head<2>().squaredNorm() * l[k].head<2>()) *
            f0;
    PencilResult r;
    r.xh0 = xh[0];
    r.xh1 = xh[1];
    r.E = (x0 - r.xh0).squaredNorm() + (x1 - r.xh1).squaredNorm();
    return r;
}

} // namespace optri_test
