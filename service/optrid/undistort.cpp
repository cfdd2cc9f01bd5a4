/*
 * undistort.cpp -- OpenCV's lens model inverted by Newton's method, with
 * cv::undistortPoints to convergence for the keypoints Newton cannot finish;
 * every result checked by distorting it again.
 */
#include "undistort.hpp"

#include <cmath>
#include <cstring>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace optrid
{

namespace
{

/* Buffers reused by each thread across calls: memory is bounded by the
 * largest chunk a thread has seen, and the steady state allocates nothing. */
struct Scratch {
    std::vector<size_t> left; /* indices Newton did not finish */
    std::vector<cv::Point2d> raw, und;
};

/* The lens in OpenCV's order, padded to 14 (k1 k2 p1 p2 k3 k4 k5 k6
 * s1 s2 s3 s4 tauX tauY), the pixel scale, and the tilted sensor's
 * homography and its inverse (identity without tilt). */
struct Lens {
    double k[14] = {};
    double fx = 0, fy = 0, cx = 0, cy = 0;
    bool tilt = false;
    cv::Matx33d H = cv::Matx33d::eye(), Hinv = cv::Matx33d::eye();
};

Lens make_lens(const Camera &cam)
{
    Lens L;
    for (size_t i = 0; i < cam.D.size() && i < 14; ++i)
        L.k[i] = cam.D[i];
    L.fx = cam.K[0][0];
    L.fy = cam.K[1][1];
    L.cx = cam.K[0][2];
    L.cy = cam.K[1][2];
    if (L.k[12] != 0.0 || L.k[13] != 0.0) {
        /* The tilt model as OpenCV defines it (calib3d/distortion_model.hpp):
         * rotate about x by tauX and about y by tauY, then project back onto
         * the plane z = 1 along the optical axis. */
        const double cx = std::cos(L.k[12]), sx = std::sin(L.k[12]);
        const double cy = std::cos(L.k[13]), sy = std::sin(L.k[13]);
        const cv::Matx33d Rx(1, 0, 0, 0, cx, sx, 0, -sx, cx);
        const cv::Matx33d Ry(cy, 0, -sy, 0, 1, 0, sy, 0, cy);
        const cv::Matx33d Rxy = Ry * Rx;
        const cv::Matx33d Pz(Rxy(2, 2), 0, -Rxy(0, 2), 0, Rxy(2, 2), -Rxy(1, 2), 0, 0, 1);
        L.H = Pz * Rxy;
        L.Hinv = L.H.inv();
        L.tilt = true;
    }
    return L;
}

/* The distortion of a normalised point (before the tilt), and its 2x2
 * Jacobian J (row-major). */
void distort(const Lens &L, double x, double y, double *xd, double *yd, double J[4])
{
    const double *k = L.k;
    const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
    const double a = 1.0 + k[0] * r2 + k[1] * r4 + k[4] * r6;
    const double b = 1.0 + k[5] * r2 + k[6] * r4 + k[7] * r6;
    const double c = a / b;
    /* d c / d r2 */
    const double da = k[0] + 2.0 * k[1] * r2 + 3.0 * k[4] * r4;
    const double db = k[5] + 2.0 * k[6] * r2 + 3.0 * k[7] * r4;
    const double dc = (da - c * db) / b;
    *xd = x * c + 2.0 * k[2] * x * y + k[3] * (r2 + 2.0 * x * x) + k[8] * r2 + k[9] * r4;
    *yd = y * c + k[2] * (r2 + 2.0 * y * y) + 2.0 * k[3] * x * y + k[10] * r2 + k[11] * r4;
    /* gx, gy: the derivatives by r2 of the terms that depend on x and y
     * through r2 only (the radial factor and the thin prism); d r2 / d x
     * = 2 x brings them into J. */
    const double gx = x * dc + k[8] + 2.0 * k[9] * r2;
    const double gy = y * dc + k[10] + 2.0 * k[11] * r2;
    J[0] = c + 2.0 * x * gx + 2.0 * k[2] * y + 6.0 * k[3] * x;
    J[1] = 2.0 * y * gx + 2.0 * k[2] * x + 2.0 * k[3] * y;
    J[2] = 2.0 * x * gy + 2.0 * k[2] * x + 2.0 * k[3] * y;
    J[3] = c + 2.0 * y * gy + 6.0 * k[2] * y + 2.0 * k[3] * x;
}

/* Pixels of a normalised point through the whole model: OpenCV's
 * cv::projectPoints for a ray (x, y, 1). */
void to_pixel(const Lens &L, double x, double y, double *u, double *v)
{
    double xd, yd, J[4];
    distort(L, x, y, &xd, &yd, J);
    if (L.tilt) {
        const cv::Vec3d w = L.H * cv::Vec3d(xd, yd, 1.0);
        const double s = w[2] != 0.0 ? 1.0 / w[2] : 1.0;
        xd = s * w[0];
        yd = s * w[1];
    }
    *u = L.fx * xd + L.cx;
    *v = L.fy * yd + L.cy;
}

/* Newton's method on distort(x, y) = (xd, yd), from (xd, yd) itself (where
 * OpenCV's fixed-point iteration starts).  It converges quadratically: 3
 * steps on average to the rounding floor over the image of a k1 = -0.21
 * lens, where the fixed point needs about 15 at the corners for 1e-8 px.  Returns false when it
 * does not get there, or ends where the lens folds over (det J <= 0: the root on the far side of
 * the fold is not the ray that made the keypoint); the caller then asks OpenCV. */
bool newton(const Lens &L, double xd, double yd, double *x, double *y)
{
    /* The residual, in pixels, below which a step changes nothing that
     * matters: far below the check and the input's float rounding. */
    const double scale = std::fmax(L.fx, L.fy), tol = 1e-11;
    /* Squared residuals, in px^2 (std::hypot would cost more than a step). */
    const double s2 = scale * scale, tol2 = tol * tol;
    double X = xd, Y = yd;
    double fxd, fyd, J[4], JX[4]; /* J at the point tried, JX at (X, Y) */
    distort(L, X, Y, &fxd, &fyd, JX);
    double rx = xd - fxd, ry = yd - fyd, res = (rx * rx + ry * ry) * s2;
    for (int it = 0; it < kUndistortNewtonSteps && res > tol2; ++it) {
        const double det = JX[0] * JX[3] - JX[1] * JX[2];
        if (!(det > 0.0))
            return false;
        const double dx = (JX[3] * rx - JX[1] * ry) / det, dy = (JX[0] * ry - JX[2] * rx) / det;
        /* Halve a step that makes the residual worse (far from the centre
         * of a strong lens, the first step can overshoot). */
        double t = 1.0, nres = 0.0;
        for (int h = 0; h < kUndistortHalvings; ++h, t *= 0.5) {
            distort(L, X + t * dx, Y + t * dy, &fxd, &fyd, J);
            rx = xd - fxd;
            ry = yd - fyd;
            nres = (rx * rx + ry * ry) * s2;
            if (nres < res)
                break;
        }
        if (!(nres < res))
            break; /* the rounding floor, or no descent: (X, Y) is judged below */
        X += t * dx;
        Y += t * dy;
        res = nres;
        std::memcpy(JX, J, sizeof J);
    }
    if (!(JX[0] * JX[3] - JX[1] * JX[2] > 0.0) || !(res <= kUndistortEpsPx * kUndistortEpsPx))
        return false;
    *x = X;
    *y = Y;
    return true;
}

/* The keypoint, distorted again, lands within kUndistortCheckPx of where
 * it was. */
bool lands_back(const Lens &L, double x, double y, double u, double v)
{
    double bu, bv;
    to_pixel(L, x, y, &bu, &bv);
    const double du = bu - u, dv = bv - v;
    return du * du + dv * dv <= kUndistortCheckPx * kUndistortCheckPx;
}

} // namespace

void undistort_in_place(const Camera &cam, double (*pts)[2], size_t n, size_t stride,
                        uint8_t *failed)
{
    if (cam.D.empty() || n == 0)
        return;
    const Lens L = make_lens(cam);
    thread_local Scratch s;
    s.left.clear();

    for (size_t i = 0; i < n; ++i) {
        double *p = pts[i * stride];
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
            continue; /* stays non-finite, for the core to report */
        double xd = (p[0] - L.cx) / L.fx, yd = (p[1] - L.cy) / L.fy;
        if (L.tilt) {
            const cv::Vec3d w = L.Hinv * cv::Vec3d(xd, yd, 1.0);
            xd = w[0] / w[2];
            yd = w[1] / w[2];
        }
        double x, y;
        /* Without tilt, Newton's own residual is the check: it is the
         * forward error in pixels (scaled by the larger focal length),
         * and below kUndistortEpsPx, far inside kUndistortCheckPx. */
        if (newton(L, xd, yd, &x, &y) && (!L.tilt || lands_back(L, x, y, p[0], p[1]))) {
            p[0] = L.fx * x + L.cx;
            p[1] = L.fy * y + L.cy;
        } else {
            s.left.push_back(i);
        }
    }
    if (s.left.empty())
        return;

    /* What Newton did not finish: OpenCV's fixed point, to convergence. */
    s.raw.resize(s.left.size());
    for (size_t j = 0; j < s.left.size(); ++j) {
        const double *p = pts[s.left[j] * stride];
        s.raw[j] = cv::Point2d(p[0], p[1]);
    }
    const cv::Matx33d K(&cam.K[0][0]);
    const cv::Mat D(1, (int)cam.D.size(), CV_64F, const_cast<double *>(cam.D.data()));
    const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                    kUndistortMaxIterations, kUndistortEpsPx);
    /* P = K: the result is in pixels of K, which is what the rig's
     * P = K [R | t] expects. */
    cv::undistortPoints(s.raw, s.und, K, D, cv::noArray(), K, criteria);
    for (size_t j = 0; j < s.left.size(); ++j) {
        double *p = pts[s.left[j] * stride];
        const double x = (s.und[j].x - L.cx) / L.fx, y = (s.und[j].y - L.cy) / L.fy;
        if (!std::isfinite(x) || !std::isfinite(y) || !lands_back(L, x, y, p[0], p[1])) {
            failed[s.left[j]] = 1;
            continue;
        }
        p[0] = s.und[j].x;
        p[1] = s.und[j].y;
    }
}

} // namespace optrid
