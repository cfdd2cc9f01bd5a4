/*
 * triangulate.cpp -- optri::triangulatePoints, the two-view form of
 * cv::triangulatePoints and the N-view form of cv::sfm::triangulatePoints.
 */
#include "arrays.hpp"

#include <string>
#include <vector>

namespace optri
{

using detail::Points;

namespace
{

const char kFn[] = "optri::triangulatePoints";

/* Per-point reports, collected as the core hands out results. */
struct Reports {
    std::vector<double> err;
    std::vector<int> status;
    std::vector<int> iters;
    std::vector<int> views;    // bit masks, as CV_32S
    std::vector<int> rejected;
    std::vector<double> angle;

    explicit Reports(int n) : err(n), status(n), iters(n), views(n), rejected(n), angle(n) {}
    void take(int i, const optri_result_t &r)
    {
        err[i] = r.err_px2;
        status[i] = static_cast<int>(r.status);
        iters[i] = r.iterations;
        views[i] = static_cast<int>(r.views);
        rejected[i] = static_cast<int>(r.rejected);
        angle[i] = r.angle_deg;
    }
};

void requireSameCount(const std::vector<Points> &views, const std::vector<std::string> &names)
{
    for (size_t k = 1; k < views.size(); k++) {
        if (views[k].n() != views[0].n()) {
            CV_Error(cv::Error::StsUnmatchedSizes,
                     std::string(kFn) + ": " + names[0] + " has " + std::to_string(views[0].n()) +
                         " points but " + names[k] + " has " + std::to_string(views[k].n()) +
                         "; every view must hold the same points");
        }
    }
}

/* The N-view point input is a list of per-view arrays. */
bool isListOfArrays(cv::InputArrayOfArrays a)
{
    const int k = a.kind();
    return k == cv::_InputArray::STD_VECTOR_MAT || k == cv::_InputArray::STD_ARRAY_MAT ||
           k == cv::_InputArray::STD_VECTOR_VECTOR || k == cv::_InputArray::STD_VECTOR_UMAT;
}

/* The matrices: a list of Mats, or a std::vector<Matx34d / Matx34f>, which
 * OpenCV presents as one column of 12-channel elements. */
int readCameras(cv::InputArrayOfArrays a, std::vector<std::string> &names,
                double P[OPTRI_MAX_VIEWS][3][4], int max_views)
{
    const bool matx = a.kind() == cv::_InputArray::STD_VECTOR &&
                      (a.type() == CV_64FC(12) || a.type() == CV_32FC(12));
    if (!isListOfArrays(a) && !matx) {
        CV_Error(cv::Error::StsBadArg, std::string(kFn) +
                                           ": projection_matrices must be a list of 3x4 matrices "
                                           "(std::vector<cv::Mat> or std::vector<cv::Matx34d>)");
    }
    const int n = static_cast<int>(a.total());
    if (n < 2 || n > max_views) {
        return n; // the caller reports counts, together with the points' count
    }
    // One row of 12 values per matrix, whichever way OpenCV oriented the vector.
    const cv::Mat all = matx ? a.getMat().reshape(1, n) : cv::Mat();
    for (int k = 0; k < n; k++) {
        names.push_back("projection_matrices[" + std::to_string(k) + "]");
        const cv::Mat m = matx ? all.row(k).reshape(1, 3) : a.getMat(k);
        detail::readCamera(m, kFn, names.back(), P[k]);
    }
    return n;
}

/* The whole job once the inputs are read: rig, batch, results.  X gets the
 * homogeneous point (4 rows) or the Euclidean one (3 rows). */
void run(int nv, const double P[][3][4], const std::vector<Points> &views,
         const std::vector<std::string> &matrix_names, const TriangulationOptions &options,
         bool fall_back_to_linear, cv::Mat_<double> &X, Reports &rep)
{
    optri_options_t opt = detail::coreOptions(options, kFn);
    optri_rig_t rig;
    detail::initRig(rig, nv, P, options.f0, kFn, matrix_names);
    if (fall_back_to_linear && optri_rig_supports(&rig, opt.method) == OPTRI_ERR_UNSUPPORTED) {
        // Documented: views the optimal method does not serve (yet) get the
        // linear method, whose iteration count 0 shows it.
        opt.method = OPTRI_METHOD_LINEAR;
    }
    detail::requireSupported(rig, opt.method, kFn);
    detail::triangulateAll(rig, opt, views, kFn, [&](int i, const optri_result_t &r) {
        for (int c = 0; c < X.rows; c++) {
            X(c, i) = X.rows == 4 ? r.X_h[c] : r.X_world[c];
        }
        rep.take(i, r);
    });
}

void twoView(cv::InputArray projMatr1, cv::InputArray projMatr2, cv::InputArray projPoints1,
             cv::InputArray projPoints2, cv::OutputArray points4D,
             const TriangulationOptions &options, cv::OutputArray errors, cv::OutputArray statuses,
             cv::OutputArray iterations, cv::OutputArray angles)
{
    const std::vector<std::string> matrix_names = {"projMatr1", "projMatr2"};
    const std::vector<std::string> point_names = {"projPoints1", "projPoints2"};
    double P[2][3][4];
    detail::readCamera(projMatr1.getMat(), kFn, matrix_names[0], P[0]);
    detail::readCamera(projMatr2.getMat(), kFn, matrix_names[1], P[1]);
    std::vector<Points> views;
    views.push_back(
        detail::readPoints(projPoints1.getMat(), projPoints1.type(), kFn, point_names[0]));
    views.push_back(
        detail::readPoints(projPoints2.getMat(), projPoints2.type(), kFn, point_names[1]));
    requireSameCount(views, point_names);

    const int n = views[0].n();
    cv::Mat_<double> X(4, n);
    Reports rep(n);
    run(2, P, views, matrix_names, options, false, X, rep);

    // cv::triangulatePoints: 4xN, single-channel, the depth of projPoints1.
    const int depth = views[0].depth;
    if (n == 0) {
        points4D.create(4, 0, depth);
    } else {
        X.convertTo(points4D, depth);
    }
    detail::writeReports(rep.err, rep.status, rep.iters, rep.angle, errors, statuses, iterations,
                         angles);
}

void nView(cv::InputArrayOfArrays points2d, cv::InputArrayOfArrays projection_matrices,
           cv::OutputArray points3d, const TriangulationOptions &options, cv::OutputArray errors,
           cv::OutputArray statuses, cv::OutputArray iterations, cv::OutputArray used,
           cv::OutputArray rejected, cv::OutputArray angles)
{
    if (!isListOfArrays(points2d)) {
        CV_Error(cv::Error::StsBadArg, std::string(kFn) +
                                           ": points2d must be a list of per-view point arrays "
                                           "(std::vector<cv::Mat> or std::vector<std::vector<cv::"
                                           "Point2d>>)");
    }
    const int nv = static_cast<int>(points2d.total());
    std::vector<std::string> matrix_names;
    double P[OPTRI_MAX_VIEWS][3][4];
    const int nm = readCameras(projection_matrices, matrix_names, P, OPTRI_MAX_VIEWS);
    if (nv != nm) {
        CV_Error(cv::Error::StsUnmatchedSizes,
                 std::string(kFn) + ": points2d has " + std::to_string(nv) +
                     " views but projection_matrices has " + std::to_string(nm) + " matrices");
    }
    if (nv < 2) {
        CV_Error(cv::Error::StsBadSize, std::string(kFn) + ": " + std::to_string(nv) +
                                            " views given; triangulation needs at least 2");
    }
    if (nv > OPTRI_MAX_VIEWS) {
        CV_Error(cv::Error::StsOutOfRange,
                 std::string(kFn) + ": " + std::to_string(nv) + " views given; at most " +
                     std::to_string(OPTRI_MAX_VIEWS) + " (OPTRI_MAX_VIEWS) are supported");
    }
    std::vector<std::string> point_names;
    std::vector<Points> views;
    for (int k = 0; k < nv; k++) {
        point_names.push_back("points2d[" + std::to_string(k) + "]");
        views.push_back(detail::readPoints(points2d.getMat(k), points2d.type(k), kFn,
                                           point_names.back(), true));
    }
    requireSameCount(views, point_names);

    const int n = views[0].n();
    cv::Mat_<double> X(3, n);
    Reports rep(n);
    run(nv, P, views, matrix_names, options, true, X, rep);

    // cv::sfm::triangulatePoints: 3xN CV_64F whatever the input depth.
    if (n == 0) {
        points3d.create(3, 0, CV_64F);
    } else {
        X.copyTo(points3d);
    }
    detail::writeReports(rep.err, rep.status, rep.iters, rep.angle, errors, statuses, iterations,
                         angles);
    detail::writeInts(rep.views, used);
    detail::writeInts(rep.rejected, rejected);
}

} // namespace

void triangulatePoints(cv::InputArray projMatr1, cv::InputArray projMatr2,
                       cv::InputArray projPoints1, cv::InputArray projPoints2,
                       cv::OutputArray points4D)
{
    twoView(projMatr1, projMatr2, projPoints1, projPoints2, points4D, TriangulationOptions(),
            cv::noArray(), cv::noArray(), cv::noArray(), cv::noArray());
}

void triangulatePoints(cv::InputArray projMatr1, cv::InputArray projMatr2,
                       cv::InputArray projPoints1, cv::InputArray projPoints2,
                       cv::OutputArray points4D, const TriangulationOptions &options,
                       cv::OutputArray errors, cv::OutputArray statuses, cv::OutputArray iterations,
                       cv::OutputArray angles)
{
    twoView(projMatr1, projMatr2, projPoints1, projPoints2, points4D, options, errors, statuses,
            iterations, angles);
}

void triangulatePoints(cv::InputArrayOfArrays points2d, cv::InputArrayOfArrays projection_matrices,
                       cv::OutputArray points3d)
{
    nView(points2d, projection_matrices, points3d, TriangulationOptions(), cv::noArray(),
          cv::noArray(), cv::noArray(), cv::noArray(), cv::noArray(), cv::noArray());
}

void triangulatePoints(cv::InputArrayOfArrays points2d, cv::InputArrayOfArrays projection_matrices,
                       cv::OutputArray points3d, const TriangulationOptions &options,
                       cv::OutputArray errors, cv::OutputArray statuses, cv::OutputArray iterations,
                       cv::OutputArray views, cv::OutputArray rejected, cv::OutputArray angles)
{
    nView(points2d, projection_matrices, points3d, options, errors, statuses, iterations, views,
          rejected, angles);
}

} // namespace optri
