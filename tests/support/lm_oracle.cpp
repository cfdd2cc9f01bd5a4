#include "lm_oracle.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace optri_test
{

namespace
{

const double kInf = std::numeric_limits<double>::infinity();

// E at Xh; +inf when Xh lies on some camera's principal plane (w = 0),
// where the projection is undefined and E has a barrier.
double error_at(const std::vector<Mat34> &P, const Points2 &x, const Eigen::Vector4d &Xh)
{
    double E = 0.0;
    for (size_t k = 0; k < P.size(); ++k) {
        Eigen::Vector3d y = P[k] * Xh;
        if (!(y(2) != 0.0))
            return kInf;
        E += (x[k] - y.head<2>() / y(2)).squaredNorm();
    }
    return std::isfinite(E) ? E : kInf;
}

int largest_coordinate(const Eigen::Vector4d &Xh)
{
    int m = 0;
    Xh.cwiseAbs().maxCoeff(&m);
    return m;
}

} // namespace

double lm_local(const std::vector<Mat34> &P, const Points2 &x, Eigen::Vector4d &Xh)
{
    const int n = static_cast<int>(P.size());
    double E = error_at(P, x, Xh);
    if (!std::isfinite(E))
        return kInf;
    double mu = 1e-3;
    for (int it = 0; it < 400; ++it) {
        // Affine chart: the largest coordinate is held at 1, the other
        // three are the free parameters.  Scaling Xh does not change E.
        int m = largest_coordinate(Xh);
        Xh /= Xh(m);
        int free_idx[3], c = 0;
        for (int i = 0; i < 4; ++i)
            if (i != m)
                free_idx[c++] = i;

        // Normal equations accumulated view by view (no heap in the loop).
        Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
        Eigen::Vector3d g = Eigen::Vector3d::Zero(); // J^T r, r = x - pi, J = d pi
        for (int k = 0; k < n; ++k) {
            Eigen::Vector3d y = P[k] * Xh;
            double u = y(0) / y(2), v = y(1) / y(2);
            Eigen::Vector2d r(x[k](0) - u, x[k](1) - v);
            Eigen::Matrix<double, 2, 3> Jk;
            for (int j = 0; j < 3; ++j) {
                int col = free_idx[j];
                Jk(0, j) = (P[k](0, col) - u * P[k](2, col)) / y(2);
                Jk(1, j) = (P[k](1, col) - v * P[k](2, col)) / y(2);
            }
            A += Jk.transpose() * Jk;
            g += Jk.transpose() * r;
        }
        double dmax = A.diagonal().maxCoeff();
        if (!(dmax > 0.0) || !std::isfinite(dmax))
            break;

        // The Gauss-Newton model's largest possible gain, g^T A^-1 g: when
        // even that is negligible we are at the minimum.  (The damped
        // step's own prediction would shrink with mu and stop too early.)
        // The floor is far below any difference the tests resolve.
        double gn_gain = g.dot(A.ldlt().solve(g));
        if (std::isfinite(gn_gain) && gn_gain <= 1e-15 * E + 1e-26)
            return E;

        bool accepted = false;
        while (!accepted && mu < 1e12) {
            Eigen::Matrix3d Ad = A;
            for (int j = 0; j < 3; ++j)
                Ad(j, j) += mu * std::max(A(j, j), 1e-12 * dmax);
            // Minimise ||r - J d||^2 + damping: (J^T J + mu D) d = J^T r.
            Eigen::Vector3d d = Ad.ldlt().solve(g);
            if (!d.allFinite())
                break;
            Eigen::Vector4d trial = Xh;
            for (int j = 0; j < 3; ++j)
                trial(free_idx[j]) += d(j);
            double Et = error_at(P, x, trial);
            if (Et < E) {
                accepted = true;
                double gain = E - Et;
                Xh = trial;
                E = Et;
                mu = std::max(mu / 5.0, 1e-12);
                if (gain <= 1e-15 * E)
                    return E;
            } else {
                mu *= 4.0;
            }
        }
        if (!accepted)
            break;
    }
    return E;
}

OracleResult lm_oracle(const std::vector<Mat34> &P_world, const Points2 &x)
{
    const size_t n = P_world.size();
    // Work in a frame centred on the finite camera centres and scaled by
    // their spread, so that the chart switch and the start depths are
    // scale-free.  Affine cameras have their centre at infinity; with fewer
    // than two finite centres the DLT point anchors the frame.
    const Eigen::Vector4d dlt_world = triangulate_dlt(P_world, x);
    std::vector<Eigen::Vector3d> C;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const Mat34 &Pk : P_world)
        if (!is_affine(Pk))
            C.push_back(camera_centre(Pk));
    for (const Eigen::Vector3d &Ck : C)
        centroid += Ck / static_cast<double>(C.size());
    double spread = 0.0;
    for (const Eigen::Vector3d &Ck : C)
        spread = std::max(spread, (Ck - centroid).norm());
    if (C.size() < 2 && dlt_world(3) != 0.0) {
        const Eigen::Vector3d Xd = dlt_world.head<3>() / dlt_world(3);
        spread = C.empty() ? 1.0 : (C[0] - Xd).norm();
        if (C.empty())
            centroid = Xd;
    }
    if (!(spread > 0.0) || !std::isfinite(spread))
        spread = 1.0;
    Eigen::Matrix4d H = Eigen::Matrix4d::Identity(); // X_world = H X_norm
    H.topLeftCorner<3, 3>() *= spread;
    H.topRightCorner<3, 1>() = centroid;
    std::vector<Mat34> P;
    for (const Mat34 &Pk : P_world) {
        Mat34 Q = Pk * H;
        P.push_back(Q / Q.norm());
    }

    std::vector<Eigen::Vector4d> starts;
    Eigen::Vector4d dlt = H.inverse() * dlt_world;
    starts.push_back(dlt / dlt.norm());
    for (size_t k = 0; k < n; ++k) {
        // The ray of x_k: X0 + s d.  A perspective camera's starts at its
        // centre (plus the ray's point at infinity); an affine camera's ray
        // is a line of direction d through its point nearest the origin.
        Eigen::Vector3d X0, d;
        if (!is_affine(P_world[k])) {
            X0 = (camera_centre(P_world[k]) - centroid) / spread;
            d = P[k].leftCols<3>().partialPivLu().solve(Eigen::Vector3d(x[k](0), x[k](1), 1.0));
            d.normalize();
            starts.push_back(Eigen::Vector4d(d(0), d(1), d(2), 0.0));
        } else {
            const Eigen::Matrix<double, 2, 3> A = P[k].block<2, 3>(0, 0);
            const Eigen::Vector2d b = x[k] * P[k](2, 3) - P[k].block<2, 1>(0, 3);
            X0 = A.transpose() * (A * A.transpose()).inverse() * b;
            d = A.row(0).transpose().cross(A.row(1).transpose()).normalized();
            starts.push_back(Eigen::Vector4d(X0(0), X0(1), X0(2), 1.0).normalized());
        }
        for (int j = 0; j <= 10; ++j) {
            double t = 0.03 * std::pow(3.0, j);
            for (double s : {t, -t}) {
                Eigen::Vector3d X = X0 + s * d;
                starts.push_back(Eigen::Vector4d(X(0), X(1), X(2), 1.0).normalized());
            }
        }
    }

    OracleResult best;
    best.E = kInf;
    best.Xh = Eigen::Vector4d::Constant(std::numeric_limits<double>::quiet_NaN());
    best.starts = 0;
    std::vector<LocalMinimum> minima;
    for (Eigen::Vector4d Xh : starts) {
        ++best.starts;
        double E = lm_local(P, x, Xh);
        if (!std::isfinite(E))
            continue;
        minima.push_back({E, Xh});
        if (E < best.E) {
            best.E = E;
            best.Xh = Xh;
        }
    }
    std::stable_sort(minima.begin(), minima.end(),
                     [](const LocalMinimum &a, const LocalMinimum &b) { return a.E < b.E; });
    // Back to the world frame (unit norm, w >= 0); E measured there.
    auto to_world = [&](const Eigen::Vector4d &Xn) {
        Eigen::Vector4d Xw = H * Xn;
        Xw /= Xw.norm();
        return Xw(3) < 0.0 ? Eigen::Vector4d(-Xw) : Xw;
    };
    best.distinct_minima = 0;
    for (size_t i = 0; i < minima.size(); ++i)
        if (i == 0 || minima[i].E > minima[i - 1].E * (1.0 + 1e-6)) {
            ++best.distinct_minima;
            const Eigen::Vector4d Xw = to_world(minima[i].Xh);
            best.minima.push_back({error_at(P_world, x, Xw), Xw});
        }

    if (std::isfinite(best.E)) {
        best.Xh = to_world(best.Xh);
        best.E = error_at(P_world, x, best.Xh);
    }
    best.X = best.Xh.head<3>() / best.Xh(3);
    return best;
}

} // namespace optri_test
