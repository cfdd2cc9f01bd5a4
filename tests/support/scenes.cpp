#include "scenes.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace optri_test
{

namespace
{

const double kDeg = M_PI / 180.0;

// A unit vector perpendicular to v.
Eigen::Vector3d perpendicular(Rng &rng, const Eigen::Vector3d &v)
{
    for (;;) {
        Eigen::Vector3d w = v.cross(rng.unit_vector());
        if (w.norm() > 0.1)
            return w.normalized();
    }
}

// Ordinary intrinsics: square-ish pixels, little or no skew.
Intrinsics random_intrinsics(Rng &rng)
{
    Intrinsics in;
    in.focal = rng.uniform(400.0, 1500.0);
    in.aspect = rng.uniform(0.95, 1.05);
    in.skew = rng.uniform() < 0.5 ? 0.0 : rng.uniform(-0.02, 0.02) * in.focal;
    in.cx = rng.uniform(400.0, 600.0);
    in.cy = rng.uniform(400.0, 600.0);
    return in;
}

// Intrinsics far from the textbook ones.
Intrinsics skewed_intrinsics(Rng &rng)
{
    Intrinsics in;
    in.focal = rng.uniform(300.0, 2000.0);
    in.aspect = rng.log_uniform(0.5, 2.0);
    in.skew = (rng.uniform() < 0.5 ? -1.0 : 1.0) * rng.uniform(0.1, 0.5) * in.focal;
    in.cx = rng.uniform(-200.0, 1200.0);
    in.cy = rng.uniform(-200.0, 1200.0);
    return in;
}

// A camera at centre looking near target with a random roll.
Mat34 aim(Rng &rng, const Intrinsics &in, const Eigen::Vector3d &centre,
          const Eigen::Vector3d &target)
{
    Eigen::Vector3d up = perpendicular(rng, target - centre);
    return look_at_camera(in, centre, target, up);
}

double angle_between(const Eigen::Vector3d &a, const Eigen::Vector3d &b)
{
    return std::atan2(a.cross(b).norm(), a.dot(b));
}

// A point 1e-12 .. 1e-3 px from p, in a random direction.
Eigen::Vector2d next_to(Rng &rng, const Eigen::Vector2d &p, double *d)
{
    *d = rng.log_uniform(1e-12, 1e-3);
    const double a = rng.uniform(0.0, 2.0 * M_PI);
    return p + *d * Eigen::Vector2d(std::cos(a), std::sin(a));
}

Config &near_epipole_config(Rng &rng, int n_views, Config &c)
{
    const Eigen::Vector3d w = rng.unit_vector();
    const Eigen::Vector3d C0 = rng.in_cube(1.0);
    const double s = rng.uniform(0.3, 2.0);
    const Eigen::Vector3d C1 = C0 + s * w;
    for (const Eigen::Vector3d &C : {C0, C1}) {
        Eigen::Vector3d target = C + 10.0 * w + 10.0 * std::tan(3.0 * kDeg) * rng.in_cube(1.0);
        c.P.push_back(aim(rng, random_intrinsics(rng), C, target));
    }
    const double z = rng.uniform(3.0, 15.0);
    c.X_true = C1 + z * w;
    for (int k = 2; k < n_views; ++k) {
        const Eigen::Vector3d side = perpendicular(rng, w);
        const Eigen::Vector3d C = C0 + rng.uniform(0.0, z) * w + rng.uniform(2.0, 6.0) * side;
        c.P.push_back(aim(rng, random_intrinsics(rng), C, c.X_true + 0.2 * rng.in_cube(1.0)));
    }
    c.x = noisy_projections(rng, c.P, c.X_true, c.sigma);
    const Points2 exact = project_all(c.P, c.X_true);
    if (n_views == 2 && rng.uniform() < 1.0 / 3.0) {
        // Next to camera 0's centre: view 1 on the image of that centre,
        // view 0 anywhere in its image (this is a legal, if odd, input).
        c.X_true = C0;
        c.x[0] = Eigen::Vector2d(rng.uniform(0.0, 1000.0), rng.uniform(0.0, 1000.0));
        c.x[1] = next_to(rng, project(c.P[1], C0), &c.epipole_px);
        return c;
    }
    c.x[0] = next_to(rng, exact[0], &c.epipole_px);
    if (rng.uniform() < 0.5) {
        double d1;
        c.x[1] = next_to(rng, exact[1], &d1);
    }
    return c;
}

} // namespace

Scene paper_scene(const std::string &name)
{
    std::ifstream in(OPTRI_SCENES_FILE);
    if (!in)
        throw std::runtime_error(std::string("cannot open ") + OPTRI_SCENES_FILE);
    Scene s;
    bool mine = false;
    int row = 3; // rows of the current camera read so far
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
        std::istringstream words(line);
        std::string key;
        if (!(words >> key) || key[0] == '#')
            continue;
        auto bad = [&] {
            throw std::runtime_error(std::string(OPTRI_SCENES_FILE) + " line " + std::to_string(n) +
                                     ": cannot read '" + line + "'");
        };
        if (key == "scene") {
            std::string which;
            words >> which;
            mine = which == name;
            continue;
        }
        if (!mine)
            continue;
        if (key == "image") {
            if (!(words >> s.width >> s.height))
                bad();
        } else if (key == "camera") {
            if (row != 3)
                bad();
            s.P.emplace_back(Mat34::Zero());
            row = 0;
        } else if (key == "point") {
            Eigen::Vector3d X;
            if (!(words >> X.x() >> X.y() >> X.z()))
                bad();
            s.X.push_back(X);
        } else {
            if (row >= 3)
                bad();
            std::istringstream nums(line);
            for (int c = 0; c < 4; ++c)
                if (!(nums >> s.P.back()(row, c)))
                    bad();
            ++row;
        }
    }
    if (s.P.empty() || s.X.empty() || row != 3)
        throw std::runtime_error(std::string(OPTRI_SCENES_FILE) + ": no complete scene '" + name +
                                 "'");
    return s;
}

Scene planar_grid_scene()
{
    return paper_scene("planar");
}

Scene curved_grid_scene()
{
    return paper_scene("curved");
}

Points2 project_all(const std::vector<Mat34> &P, const Eigen::Vector3d &X)
{
    Points2 x;
    for (const Mat34 &Pk : P)
        x.push_back(project(Pk, X));
    return x;
}

Points2 noisy_projections(Rng &rng, const std::vector<Mat34> &P, const Eigen::Vector3d &X,
                          double sigma)
{
    Points2 x = project_all(P, X);
    for (Eigen::Vector2d &p : x) {
        double nx = rng.normal();
        double ny = rng.normal();
        p += sigma * Eigen::Vector2d(nx, ny);
    }
    return x;
}

const char *family_name(Family f)
{
    switch (f) {
    case Family::generic:
        return "generic";
    case Family::short_baseline:
        return "short_baseline";
    case Family::collinear:
        return "collinear";
    case Family::trifocal_plane:
        return "trifocal_plane";
    case Family::skewed:
        return "skewed";
    case Family::forward_motion:
        return "forward_motion";
    case Family::identical_pair:
        return "identical_pair";
    case Family::nearly_parallel:
        return "nearly_parallel";
    case Family::near_epipole:
        return "near_epipole";
    case Family::affine:
        return "affine";
    case Family::mixed:
        return "mixed";
    }
    return "?";
}

Config random_config(Rng &rng, int n_views, Family family, double sigma_lo, double sigma_hi)
{
    Config c;
    c.sigma = rng.log_uniform(sigma_lo, sigma_hi);
    c.X_true = rng.in_cube(1.0);
    switch (family) {
    case Family::generic:
    case Family::skewed:
    case Family::identical_pair: {
        // Centres 3..8 from the origin, within 70 degrees of a common
        // direction and at least 10 degrees apart (seen from the origin),
        // so that no two rays are close to parallel.
        Eigen::Vector3d base = rng.unit_vector();
        std::vector<Eigen::Vector3d> C;
        while (static_cast<int>(C.size()) < n_views) {
            Eigen::Vector3d u = rng.unit_vector();
            if (angle_between(u, base) > 70.0 * kDeg)
                continue;
            bool ok = true;
            for (const Eigen::Vector3d &D : C)
                ok = ok && angle_between(u, D) > 10.0 * kDeg;
            if (ok)
                C.push_back(u);
        }
        for (Eigen::Vector3d &u : C) {
            Intrinsics in =
                family == Family::skewed ? skewed_intrinsics(rng) : random_intrinsics(rng);
            c.P.push_back(aim(rng, in, rng.uniform(3.0, 8.0) * u, rng.in_cube(0.5)));
        }
        if (family == Family::identical_pair)
            c.P[1] = c.P[0];
        break;
    }
    case Family::nearly_parallel: {
        // A camera array: centres within b of each other in the plane
        // perpendicular to a common viewing direction, axes parallel to
        // within 1 degree, the point 20..200 b ahead (parallax 0.5 .. 5 %).
        Eigen::Vector3d w = rng.unit_vector();
        Eigen::Vector3d a = perpendicular(rng, w), bdir = w.cross(a);
        double b = rng.uniform(0.1, 1.0);
        double z = rng.uniform(20.0, 200.0) * b;
        c.X_true = z * w + 0.2 * z * (rng.uniform(-1.0, 1.0) * a + rng.uniform(-1.0, 1.0) * bdir);
        for (int k = 0; k < n_views; ++k) {
            Eigen::Vector3d C = b * (rng.uniform(-0.5, 0.5) * a + rng.uniform(-0.5, 0.5) * bdir);
            Eigen::Vector3d target = C + 10.0 * w + 10.0 * std::tan(1.0 * kDeg) * rng.in_cube(1.0);
            c.P.push_back(aim(rng, random_intrinsics(rng), C, target));
        }
        break;
    }
    case Family::short_baseline: {
        Eigen::Vector3d C0 = rng.uniform(3.0, 8.0) * rng.unit_vector();
        double b = rng.log_uniform(0.003, 0.03) * C0.norm();
        Eigen::Vector3d target = rng.in_cube(0.5);
        for (int k = 0; k < n_views; ++k) {
            Eigen::Vector3d C = k == 0 ? C0 : Eigen::Vector3d(C0 + b * rng.unit_vector());
            c.P.push_back(aim(rng, random_intrinsics(rng), C, target));
        }
        break;
    }
    case Family::collinear: {
        // A line through A whose direction makes 30..90 degrees with the
        // viewing direction; centres spread 0.3..3 units apart along it.
        Eigen::Vector3d u = rng.unit_vector();
        Eigen::Vector3d A = rng.uniform(4.0, 8.0) * u;
        double tilt = rng.uniform(30.0, 90.0) * kDeg;
        Eigen::Vector3d w = std::cos(tilt) * u + std::sin(tilt) * perpendicular(rng, u);
        double L = rng.uniform(0.3, 3.0);
        for (int k = 0; k < n_views; ++k) {
            double s = L * (k - 0.5 * (n_views - 1)) + rng.uniform(-0.2, 0.2) * L;
            c.P.push_back(aim(rng, random_intrinsics(rng), A + s * w, rng.in_cube(0.5)));
        }
        break;
    }
    case Family::trifocal_plane: {
        // Centres in the plane spanned by a, b; the point 1e-4..1e-2 off it.
        Eigen::Vector3d n = rng.unit_vector();
        Eigen::Vector3d a = perpendicular(rng, n);
        Eigen::Vector3d b = n.cross(a);
        double phi = rng.uniform(0.0, 2.0 * M_PI);
        double step = rng.uniform(20.0, 60.0) * kDeg;
        for (int k = 0; k < n_views; ++k) {
            double p = phi + k * step;
            Eigen::Vector3d C = rng.uniform(3.0, 8.0) * (std::cos(p) * a + std::sin(p) * b);
            Eigen::Vector3d target = rng.uniform(-0.5, 0.5) * a + rng.uniform(-0.5, 0.5) * b;
            c.P.push_back(look_at_camera(random_intrinsics(rng), C, target, n));
        }
        double off = (rng.uniform() < 0.5 ? -1.0 : 1.0) * rng.log_uniform(1e-4, 1e-2);
        c.X_true = rng.uniform(-1.0, 1.0) * a + rng.uniform(-1.0, 1.0) * b + off * n;
        break;
    }
    case Family::forward_motion: {
        // Centres at 0, -s, -2s, ... along w, all looking down +w (a few
        // degrees of wobble); the point 5..15 units ahead and within
        // 1 degree of the line, seen from the first centre.
        Eigen::Vector3d w = rng.unit_vector();
        double s = rng.uniform(0.3, 2.0);
        double z = rng.uniform(5.0, 15.0);
        double alpha = rng.uniform(0.0, 1.0) * kDeg;
        Eigen::Vector3d p = perpendicular(rng, w);
        c.X_true = z * w + z * std::tan(alpha) * p;
        for (int k = 0; k < n_views; ++k) {
            Eigen::Vector3d C = -s * k * w;
            Eigen::Vector3d target = C + 10.0 * w + 10.0 * std::tan(3.0 * kDeg) * rng.in_cube(1.0);
            c.P.push_back(aim(rng, random_intrinsics(rng), C, target));
        }
        break;
    }
    case Family::near_epipole:
        return near_epipole_config(rng, n_views, c);
    case Family::affine:
    case Family::mixed: {
        // The generic placement, each camera affine (weak perspective at the
        // distance of its target) or, in a mixed rig, by a coin -- with the
        // first camera affine and the second perspective, so that both kinds
        // are there whatever the coins say.
        Eigen::Vector3d base = rng.unit_vector();
        for (int k = 0; k < n_views; ++k) {
            Eigen::Vector3d u;
            do
                u = rng.unit_vector();
            while (angle_between(u, base) > 70.0 * kDeg);
            const Eigen::Vector3d C = rng.uniform(3.0, 8.0) * u, target = rng.in_cube(0.5);
            const bool affine =
                family == Family::affine || k == 0 || (k > 1 && rng.uniform() < 0.5);
            const Eigen::Vector3d up = perpendicular(rng, target - C);
            c.P.push_back(affine ? affine_look_at_camera(random_intrinsics(rng), C, target, up)
                                 : look_at_camera(random_intrinsics(rng), C, target, up));
        }
        break;
    }
    }
    c.x = noisy_projections(rng, c.P, c.X_true, c.sigma);
    return c;
}

} // namespace optri_test
