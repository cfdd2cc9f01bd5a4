/*
 * arrays.cpp -- shape and type checks, conversion to and from the core's
 * plain arrays, and optri status codes as cv::Exception.
 */
#include "arrays.hpp"

#include <cmath>
#include <sstream>

namespace optri
{
namespace detail
{

namespace
{

std::string shapeOf(const cv::Mat &m)
{
    std::ostringstream s;
    if (m.dims > 2) {
        s << m.dims << "-dimensional";
    } else {
        s << m.rows << "x" << m.cols;
    }
    s << " " << cv::typeToString(m.type());
    return s.str();
}

std::string prefix(const char *fn, const std::string &name)
{
    return std::string(fn) + ": " + name + " ";
}

std::string depthName(int depth)
{
    // "half-float" spelled out: CV_16F is the case users do not expect to fail.
    if (depth == CV_16F) {
        return "CV_16F (half-float)";
    }
    return cv::depthToString(depth);
}

} // namespace

Points readPoints(const cv::Mat &m, int type, const char *fn, const std::string &name,
                  bool nan_pairs)
{
    const int depth = CV_MAT_DEPTH(type);
    const int cn = CV_MAT_CN(type);
    Points p;
    p.size = m.size();
    p.layout = cn == 2 ? Layout::Channels : Layout::Rows;
    // Empty input is empty output, whatever it is typed: cv::Mat() is CV_8U.
    if (m.total() == 0) {
        p.xy.create(2, 0);
        p.depth = depth == CV_32F ? CV_32F : CV_64F;
        return p;
    }
    if (depth != CV_32F && depth != CV_64F) {
        CV_Error(cv::Error::StsUnsupportedFormat,
                 prefix(fn, name) + "has depth " + depthName(depth) +
                     "; points must be CV_32F or CV_64F (integer and half-float coordinates "
                     "are refused, not reinterpreted)");
    }
    p.depth = depth;
    if (m.dims > 2) {
        CV_Error(cv::Error::StsBadSize, prefix(fn, name) + "is " + shapeOf(m) +
                                            "; expected 2xN, 1xN or Nx1 two-channel points");
    }
    cv::Mat rows; // 2xN, in the caller's depth
    if (cn == 1) {
        if (m.rows == 2) {
            rows = m;
        } else if (m.cols == 2) {
            CV_Error(cv::Error::StsBadSize,
                     prefix(fn, name) + "is " + shapeOf(m) +
                         " (Nx2); points are read as 2xN: pass it transposed (.t()) or as Nx1 "
                         "two-channel (.reshape(2))");
        } else if (m.rows == 3 || m.rows == 4) {
            CV_Error(cv::Error::StsBadSize,
                     prefix(fn, name) + "is " + shapeOf(m) +
                         " (3xN or 4xN); homogeneous points are not accepted: convert them "
                         "with cv::convertPointsFromHomogeneous");
        } else {
            CV_Error(cv::Error::StsBadSize,
                     prefix(fn, name) + "is " + shapeOf(m) +
                         "; expected 2xN single-channel, 1xN or Nx1 two-channel points");
        }
    } else if (cn == 2) {
        if (m.rows != 1 && m.cols != 1) {
            CV_Error(cv::Error::StsBadSize, prefix(fn, name) + "is " + shapeOf(m) +
                                                "; two-channel points must be 1xN or Nx1");
        }
        // reshape() needs continuous data; a column of a wider array is not.
        const cv::Mat c = m.isContinuous() ? m : m.clone();
        rows = c.reshape(1, static_cast<int>(c.total())).t();
    } else if (cn == 3) {
        CV_Error(cv::Error::StsBadSize,
                 prefix(fn, name) + "is " + shapeOf(m) +
                     "; homogeneous (three-channel) points are not accepted: convert them with "
                     "cv::convertPointsFromHomogeneous");
    } else {
        CV_Error(cv::Error::StsBadSize,
                 prefix(fn, name) + "is " + shapeOf(m) +
                     "; expected 2xN single-channel, 1xN or Nx1 two-channel points");
    }
    rows.convertTo(p.xy, CV_64F);

    for (int i = 0; i < p.xy.cols; i++) {
        const double x = p.xy(0, i), y = p.xy(1, i);
        if (std::isfinite(x) && std::isfinite(y)) {
            continue;
        }
        if (nan_pairs && std::isnan(x) && std::isnan(y)) {
            continue; // the core's mark of a view the point lacks
        }
        std::ostringstream s;
        s << prefix(fn, name) << "point " << i << " is (" << x << ", " << y << "): "
          << (nan_pairs ? "coordinates must be finite, or both NaN for a view the point lacks "
                          "(one NaN or an Inf found)"
                        : "coordinates must be finite (NaN or Inf found)");
        CV_Error(cv::Error::StsBadArg, s.str());
    }
    return p;
}

void readCamera(const cv::Mat &m, const char *fn, const std::string &name, double P[3][4])
{
    if (m.empty()) {
        CV_Error(cv::Error::StsBadSize, prefix(fn, name) + "is empty; expected a 3x4 matrix");
    }
    if (m.dims != 2 || m.rows != 3 || m.cols != 4 || m.channels() != 1) {
        CV_Error(cv::Error::StsBadSize, prefix(fn, name) + "is " + shapeOf(m) +
                                            "; expected a 3x4 single-channel projection matrix");
    }
    if (m.depth() != CV_32F && m.depth() != CV_64F) {
        CV_Error(cv::Error::StsUnsupportedFormat,
                 prefix(fn, name) + "has depth " + depthName(m.depth()) +
                     "; projection matrices must be CV_32F or CV_64F");
    }
    cv::Mat_<double> d;
    m.convertTo(d, CV_64F);
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 4; c++) {
            P[r][c] = d(r, c);
        }
    }
}

void initRig(optri_rig_t &rig, int n_views, const double P[][3][4], double f0, const char *fn,
             const std::vector<std::string> &names)
{
    if (optri_f0_check(f0) != OPTRI_OPTION_NONE) {
        std::ostringstream s;
        s << fn << ": options.f0 " << optri_option_rule(OPTRI_OPTION_F0) << " (got " << f0 << ")";
        CV_Error(cv::Error::StsOutOfRange, s.str());
    }
    const optri_status_t s = optri_rig_init(&rig, n_views, P, f0);
    const std::string blamed =
        rig.bad_camera >= 0 && rig.bad_camera < static_cast<int>(names.size())
            ? names[rig.bad_camera]
            : std::string("a projection matrix");
    switch (s) {
    case OPTRI_OK:
    case OPTRI_DEGENERATE: // requireSupported() decides, for the method
        return;
    case OPTRI_ERR_NONFINITE:
        CV_Error(cv::Error::StsBadArg,
                 prefix(fn, blamed) + "holds NaN or Inf; projection matrices must be finite");
    case OPTRI_ERR_CAMERA:
        CV_Error(cv::Error::StsBadArg,
                 prefix(fn, blamed) + "has rank < 3: it is not a projection matrix");
    default:
        throwStatus(s, fn, "the camera set");
    }
}

void requireSupported(const optri_rig_t &rig, optri_method_t method, const char *fn)
{
    const optri_status_t s = optri_rig_supports(&rig, method);
    switch (s) {
    case OPTRI_OK:
        return;
    case OPTRI_DEGENERATE:
        CV_Error(cv::Error::StsBadArg,
                 std::string(fn) +
                     // Which rule the core applied: all centres are one, or a
                     // two- or three-view optimal rig has a shared one.
                     (rig.n_centres >= 2
                          ? ": two camera centres coincide, so the optimal method with two or "
                            "three views determines no 3-D point (Method::Linear, or a fourth "
                            "view, needs only two distinct centres)"
                          : ": all camera centres coincide, so no 3-D point is determined (the "
                            "projection matrices differ only by a homography)"));
    case OPTRI_ERR_UNSUPPORTED:
        CV_Error(cv::Error::StsNotImplemented,
                 std::string(fn) + ": " + std::to_string(rig.n_views) + " views; the " +
                     (method == OPTRI_METHOD_OPTIMAL ? "optimal" : "linear") +
                     " method serves 2 to " + std::to_string(optri_method_max_views(method)));
    default:
        throwStatus(s, fn, "the camera set");
    }
}

void throwStatus(optri_status_t s, const char *fn, const std::string &what)
{
    int code = cv::Error::StsError;
    switch (s) {
    case OPTRI_ERR_NULL:
        code = cv::Error::StsNullPtr;
        break;
    case OPTRI_ERR_SIZE:
        code = cv::Error::StsBadSize;
        break;
    case OPTRI_ERR_NONFINITE:
    case OPTRI_ERR_CAMERA:
        code = cv::Error::StsBadArg;
        break;
    case OPTRI_ERR_OPTION:
        code = cv::Error::StsOutOfRange;
        break;
    case OPTRI_ERR_UNSUPPORTED:
        code = cv::Error::StsNotImplemented;
        break;
    default:
        break;
    }
    CV_Error(code, std::string(fn) + ": " + what + ": " + optri_status_str(s) + " (optri status " +
                       std::to_string(static_cast<int>(s)) + ")");
}

void writePoints(const cv::Mat_<double> &xy, const Points &like, cv::OutputArray out)
{
    const int n = xy.cols;
    if (like.layout == Layout::Rows) {
        if (n == 0) {
            out.create(2, 0, like.depth);
            return;
        }
        xy.convertTo(out, like.depth);
        return;
    }
    const int type = CV_MAKETYPE(like.depth, 2);
    if (n == 0) {
        out.create(like.size, type);
        return;
    }
    // 2xN -> Nx2 -> Nx1 two-channel, then the caller's 1xN or Nx1.
    const cv::Mat pairs = cv::Mat(xy.t()).reshape(2, like.size.height == 1 ? 1 : n);
    cv::Mat typed;
    pairs.convertTo(typed, type);
    out.create(typed.size(), type);
    typed.copyTo(out.getMat());
}

void writeInts(const std::vector<int> &v, cv::OutputArray out)
{
    const int n = static_cast<int>(v.size());
    if (out.needed()) {
        out.create(1, n, CV_32S);
        if (n > 0) {
            cv::Mat(1, n, CV_32S, const_cast<int *>(v.data())).copyTo(out.getMat());
        }
    }
}

void writeReports(const std::vector<double> &err, const std::vector<int> &status,
                  const std::vector<int> &iters, const std::vector<double> &angle,
                  cv::OutputArray errors, cv::OutputArray statuses, cv::OutputArray iterations,
                  cv::OutputArray angles)
{
    const int na = static_cast<int>(angle.size());
    if (angles.needed()) {
        angles.create(1, na, CV_64F);
        if (na > 0) {
            cv::Mat(1, na, CV_64F, const_cast<double *>(angle.data())).copyTo(angles.getMat());
        }
    }
    const int n = static_cast<int>(err.size());
    if (errors.needed()) {
        errors.create(1, n, CV_64F);
        if (n > 0) {
            cv::Mat(1, n, CV_64F, const_cast<double *>(err.data())).copyTo(errors.getMat());
        }
    }
    writeInts(status, statuses);
    writeInts(iters, iterations);
}

} // namespace detail
} // namespace optri
