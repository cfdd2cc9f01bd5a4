/*
 * calibration.cpp -- camera rules, the FileStorage reader, rigs from
 * rig_calibration_t messages.
 */
#include "calibration.hpp"

#include <atomic>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "optri/optri.h"

namespace optrid
{

namespace
{

bool all_finite(const double *v, size_t n)
{
    for (size_t i = 0; i < n; ++i)
        if (!std::isfinite(v[i]))
            return false;
    return true;
}

std::string quoted(const std::string &s)
{
    return "\"" + s + "\"";
}

std::string fmt(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

/* Rank 3 is the core's definition of a camera: ask it, through a rig of the
 * camera with itself (which is degenerate, but only after the rank check). */
bool core_accepts_camera(const double P[3][4], std::string *why)
{
    double PP[2][3][4];
    for (int k = 0; k < 2; ++k)
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c)
                PP[k][r][c] = P[r][c];
    optri_rig_t rig;
    optri_status_t st = optri_rig_init(&rig, 2, (const double(*)[3][4])PP, OPTRI_DEFAULT_F0);
    if (st == OPTRI_OK || st == OPTRI_DEGENERATE)
        return true;
    *why = st == OPTRI_ERR_CAMERA ? "the projection matrix has rank below 3: it is not a camera"
                                  : std::string("refused by the core: ") + optri_status_str(st);
    return false;
}

} // namespace

uint64_t next_rig_uid()
{
    static std::atomic<uint64_t> counter{0};
    return ++counter;
}

bool make_camera(const CameraSpec &spec, Camera *out, CameraProblem *why)
{
    *out = Camera();
    *why = CameraProblem();
    auto problem = [why](const char *key, std::string text) {
        why->key = key;
        why->problem = std::move(text);
        return false;
    };
    if (spec.name.empty())
        return problem("name", "is missing or empty");
    if (spec.name.size() > kMaxNameLength)
        return problem("name", "is longer than " + std::to_string(kMaxNameLength) + " bytes");
    if (spec.width < 0)
        return problem("width", "is negative");
    if (spec.height < 0)
        return problem("height", "is negative");
    out->name = spec.name;
    out->width = spec.width;
    out->height = spec.height;

    if (spec.has_P) {
        if (spec.has_K || spec.has_R || spec.has_t || !spec.D.empty())
            return problem("P", "is given together with K, R, t or D: give either P or K, R, t");
        if (!all_finite(&spec.P[0][0], 12))
            return problem("P", "holds NaN or Inf");
        std::string rank;
        if (!core_accepts_camera(spec.P, &rank))
            return problem("P", rank);
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c)
                out->P[r][c] = spec.P[r][c];
        return true;
    }
    if (!spec.has_K)
        return problem("K", "is missing (give K, R and t, or P)");
    if (!spec.has_R)
        return problem("R", "is missing (give K, R and t, or P)");
    if (!spec.has_t)
        return problem("t", "is missing (give K, R and t, or P)");
    if (!all_finite(&spec.K[0][0], 9))
        return problem("K", "holds NaN or Inf");
    if (!all_finite(&spec.R[0][0], 9))
        return problem("R", "holds NaN or Inf");
    if (!all_finite(spec.t, 3))
        return problem("t", "holds NaN or Inf");
    const double(*K)[3] = spec.K;
    if (K[1][0] != 0.0 || K[2][0] != 0.0 || K[2][1] != 0.0 || K[2][2] != 1.0)
        return problem("K", "is not upper triangular with last row (0, 0, 1)");
    if (!(K[0][0] > 0.0) || !(K[1][1] > 0.0))
        return problem("K", "has a focal length that is not positive (fx " + fmt(K[0][0]) +
                                ", fy " + fmt(K[1][1]) + ")");
    const size_t nd = spec.D.size();
    if (nd != 0 && nd != 4 && nd != 5 && nd != 8 && nd != 12 && nd != 14)
        return problem("D", "has " + std::to_string(nd) +
                                " coefficients; OpenCV's model takes 4, 5, 8, 12 or 14");
    if (!all_finite(spec.D.data(), nd))
        return problem("D", "holds NaN or Inf");
    bool distorted = false;
    for (double d : spec.D)
        distorted = distorted || d != 0.0;
    /* cv::undistortPoints reads fx, fy, cx, cy only: with skew it would
     * undistort with the wrong intrinsics. */
    if (distorted && K[0][1] != 0.0)
        return problem("K", "has skew (K[0][1] = " + fmt(K[0][1]) +
                                "), which OpenCV's distortion model does not support");
    /* Orthonormal to what 7 printed digits give.  det R = -1 is allowed: a
     * left-handed world frame is a legitimate choice (the core's cheirality
     * test uses the sign of det(K R)). */
    double worst = 0.0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double dot = 0.0;
            for (int k = 0; k < 3; ++k)
                dot += spec.R[k][i] * spec.R[k][j];
            worst = std::fmax(worst, std::fabs(dot - (i == j ? 1.0 : 0.0)));
        }
    if (!(worst <= 1e-6))
        return problem("R", "is not a rotation: R^T R differs from I by " + fmt(worst));

    out->has_K = true;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
            out->K[r][c] = K[r][c];
            out->R[r][c] = spec.R[r][c];
        }
    for (int r = 0; r < 3; ++r)
        out->t[r] = spec.t[r];
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) {
            double v = 0.0;
            for (int k = 0; k < 3; ++k)
                v += K[r][k] * (c < 3 ? spec.R[k][c] : spec.t[k]);
            out->P[r][c] = v;
        }
    std::string rank;
    if (!core_accepts_camera(out->P, &rank))
        return problem("K", "K [R | t] is refused: " + rank);
    if (distorted)
        out->D = spec.D;
    return true;
}

CalibrationLimits calibration_limits()
{
    return CalibrationLimits{kMaxCamerasPerRig, kMaxDistortion};
}

bool version_ok(int64_t version, std::string *why)
{
    if (version >= 0)
        return true;
    *why = "version " + std::to_string(version) +
           " is negative: versions are 0 or more (-1 is what an answer says when no rig was "
           "used)";
    return false;
}

bool check_update(const Rig &current, const Rig &update, bool *repeat, std::string *why)
{
    *repeat = false;
    const std::string rig = "rig " + quoted(update.name);
    if (update.version < current.version) {
        *why = rig + ": version " + std::to_string(update.version) +
               " is older than the version in use, " + std::to_string(current.version) +
               ": a new calibration needs a higher version";
        return false;
    }
    if (update.version == current.version) {
        if (same_cameras(current, update)) {
            *repeat = true;
            return true;
        }
        *why = rig + ": version " + std::to_string(update.version) +
               " is in use with other cameras: a changed calibration needs a higher version "
               "(else two geometries would answer as one version)";
        return false;
    }
    return true;
}

bool same_rig(const Rig &a, const Rig &b)
{
    return a.version == b.version && same_cameras(a, b);
}

bool same_cameras(const Rig &a, const Rig &b)
{
    if (a.name != b.name || a.cameras.size() != b.cameras.size())
        return false;
    for (size_t i = 0; i < a.cameras.size(); ++i) {
        const Camera &x = a.cameras[i], &y = b.cameras[i];
        if (x.name != y.name || x.width != y.width || x.height != y.height || x.has_K != y.has_K ||
            x.D != y.D)
            return false;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c)
                if (x.P[r][c] != y.P[r][c])
                    return false;
    }
    return true;
}

/* ---- rigs from rig_calibration_t ------------------------------------- */

bool rig_from_message(const RigCalibrationFields &msg, std::shared_ptr<const Rig> *out,
                      std::string *error)
{
    std::string where = "rig " + quoted(msg.rig);
    if (msg.rig.empty() || msg.rig.size() > kMaxNameLength) {
        *error = "rig name is empty or longer than " + std::to_string(kMaxNameLength) + " bytes";
        return false;
    }
    if (msg.cameras.empty()) {
        *error = where + ": no cameras";
        return false;
    }
    if (!version_ok(msg.version, error)) {
        *error = where + ": " + *error;
        return false;
    }
    auto rig = std::make_shared<Rig>();
    rig->name = msg.rig;
    rig->version = msg.version;
    std::set<std::string> names;
    for (size_t i = 0; i < msg.cameras.size(); ++i) {
        const CameraFields &f = msg.cameras[i];
        CameraSpec spec;
        spec.name = f.name;
        spec.width = f.width;
        spec.height = f.height;
        spec.has_K = spec.has_R = spec.has_t = true;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) {
                spec.K[r][c] = f.K[r][c];
                spec.R[r][c] = f.R[r][c];
            }
        for (int r = 0; r < 3; ++r)
            spec.t[r] = f.t[r];
        spec.D = f.distortion;
        Camera cam;
        CameraProblem why;
        std::string cam_where =
            where + ": camera " + quoted(f.name) + " (cameras[" + std::to_string(i) + "])";
        if (!make_camera(spec, &cam, &why)) {
            std::string key = why.key == "D" ? "distortion" : why.key;
            *error = cam_where + ": key " + quoted(key) + ": " + why.problem;
            return false;
        }
        if (!names.insert(cam.name).second) {
            *error = cam_where + ": key \"name\": repeats an earlier camera's name";
            return false;
        }
        rig->cameras.push_back(std::move(cam));
    }
    rig->uid = next_rig_uid();
    *out = std::move(rig);
    return true;
}

/* ---- the FileStorage reader ------------------------------------------ */

namespace
{

/* A problem while reading; `where` is filled in by the caller's frames. */
struct ReadError {
    std::string key;
    std::string problem;
};

const char *node_kind(const cv::FileNode &n)
{
    if (n.isNone())
        return "empty";
    if (n.isInt())
        return "an integer";
    if (n.isReal())
        return "a number";
    if (n.isString())
        return "a string";
    if (n.isSeq())
        return "a sequence";
    if (n.isMap())
        return "a map";
    return "something else";
}

/* A matrix as given: an !!opencv-matrix node (YAML) or its JSON form, or
 * a flat sequence of numbers (returned as 1 x n). */
bool read_any_matrix(const cv::FileNode &n, const char *key, cv::Mat *out, ReadError *err)
{
    cv::Mat m;
    if (n.isSeq()) {
        std::vector<double> v;
        for (cv::FileNodeIterator it = n.begin(); it != n.end(); ++it) {
            if (!(*it).isInt() && !(*it).isReal()) {
                *err = {key, "holds " + std::string(node_kind(*it)) + " where a number belongs"};
                return false;
            }
            v.push_back((double)*it);
        }
        if (v.empty()) {
            *err = {key, "is an empty sequence"};
            return false;
        }
        m = cv::Mat(v, true).reshape(1, 1);
    } else if (n.isMap()) {
        try {
            n >> m;
        } catch (const cv::Exception &e) {
            *err = {key, "is not a readable matrix (" + e.msg + ")"};
            return false;
        }
        if (m.empty()) {
            *err = {key, "is a map but not an !!opencv-matrix"};
            return false;
        }
        if (m.channels() != 1) {
            *err = {key, "has " + std::to_string(m.channels()) + " channels (expected 1)"};
            return false;
        }
    } else {
        *err = {key, "is " + std::string(node_kind(n)) +
                         ", not a matrix (!!opencv-matrix or a sequence of numbers)"};
        return false;
    }
    m.convertTo(*out, CV_64F);
    return true;
}

/* A matrix of one of the shapes in rows_cols (pairs rows, cols); a flat
 * sequence takes the first shape whose element count it has (row-major). */
bool read_matrix(const cv::FileNode &n, const char *key, const std::vector<int> &rows_cols,
                 cv::Mat *out, ReadError *err)
{
    cv::Mat m;
    if (!read_any_matrix(n, key, &m, err))
        return false;
    for (size_t i = 0; i + 1 < rows_cols.size(); i += 2) {
        int r = rows_cols[i], c = rows_cols[i + 1];
        if (n.isSeq() && (int)m.total() == r * c) {
            *out = m.reshape(1, r).clone();
            return true;
        }
        if (m.rows == r && m.cols == c) {
            *out = m;
            return true;
        }
    }
    std::string shapes;
    for (size_t i = 0; i + 1 < rows_cols.size(); i += 2)
        shapes += (i ? " or " : "") + std::to_string(rows_cols[i]) + "x" +
                  std::to_string(rows_cols[i + 1]);
    if (n.isSeq())
        *err = {key, "has " + std::to_string(m.total()) + " numbers, expected " + shapes};
    else
        *err = {key, "is " + std::to_string(m.rows) + "x" + std::to_string(m.cols) + ", expected " +
                         shapes};
    return false;
}

/* A vector: 1 x n, n x 1, or a sequence. */
bool read_vector(const cv::FileNode &n, const char *key, std::vector<double> *out, ReadError *err)
{
    cv::Mat m;
    if (!read_any_matrix(n, key, &m, err))
        return false;
    if (m.rows != 1 && m.cols != 1) {
        *err = {key, "is " + std::to_string(m.rows) + "x" + std::to_string(m.cols) +
                         ", expected 1 x n or n x 1"};
        return false;
    }
    out->assign(m.ptr<double>(), m.ptr<double>() + m.total());
    return true;
}

bool read_int(const cv::FileNode &n, const char *key, int *out, ReadError *err)
{
    if (!n.isInt()) {
        *err = {key, "is " + std::string(node_kind(n)) + ", expected an integer"};
        return false;
    }
    *out = (int)n;
    return true;
}

bool read_string(const cv::FileNode &n, const char *key, std::string *out, ReadError *err)
{
    if (!n.isString()) {
        *err = {key, "is " + std::string(node_kind(n)) + ", expected a string"};
        return false;
    }
    *out = (std::string)n;
    if (out->empty()) {
        *err = {key, "is empty"};
        return false;
    }
    return true;
}

bool read_camera_spec(const cv::FileNode &n, CameraSpec *spec, ReadError *err)
{
    static const std::set<std::string> known = {"name", "width", "height", "K", "D", "R", "t", "P"};
    if (!n.isMap()) {
        *err = {"",
                "is " + std::string(node_kind(n)) + ", expected a map of name, K, D, R, t or P"};
        return false;
    }
    for (const std::string &k : n.keys())
        if (!known.count(k)) {
            *err = {k.c_str(), "is not a camera key (name, width, height, K, D, R, t, P)"};
            return false;
        }
    if (!read_string(n["name"], "name", &spec->name, err))
        return false;
    if (!n["width"].isNone() && !read_int(n["width"], "width", &spec->width, err))
        return false;
    if (!n["height"].isNone() && !read_int(n["height"], "height", &spec->height, err))
        return false;
    cv::Mat m;
    if (!n["P"].isNone()) {
        if (!read_matrix(n["P"], "P", {3, 4}, &m, err))
            return false;
        spec->has_P = true;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c)
                spec->P[r][c] = m.at<double>(r, c);
    }
    if (!n["K"].isNone()) {
        if (!read_matrix(n["K"], "K", {3, 3}, &m, err))
            return false;
        spec->has_K = true;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                spec->K[r][c] = m.at<double>(r, c);
    }
    if (!n["R"].isNone()) {
        /* A rotation matrix, or a Rodrigues vector as calibrateCamera and
         * solvePnP write them. */
        if (!read_matrix(n["R"], "R", {3, 3, 3, 1, 1, 3}, &m, err))
            return false;
        if (m.total() == 3) {
            if (!all_finite(m.ptr<double>(), 3)) {
                *err = {"R", "holds NaN or Inf"};
                return false;
            }
            cv::Mat R;
            cv::Rodrigues(m, R);
            m = R;
        }
        spec->has_R = true;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                spec->R[r][c] = m.at<double>(r, c);
    }
    if (!n["t"].isNone()) {
        if (!read_matrix(n["t"], "t", {3, 1, 1, 3}, &m, err))
            return false;
        spec->has_t = true;
        for (int r = 0; r < 3; ++r)
            spec->t[r] = m.ptr<double>()[r];
    }
    if (!n["D"].isNone() && !read_vector(n["D"], "D", &spec->D, err))
        return false;
    return true;
}

/* Far above any rig file (1024 rigs of 128 cameras fit in a few MB). */
constexpr long kMaxFileBytes = 256L << 20;

const char *const kFileKinds = "a calibration file is YAML (%YAML:1.0), JSON or XML holding a "
                               "sequence \"rigs\"";

bool read_text(const std::string &path, std::string *text, std::string *error)
{
    FILE *f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) {
        *error = path + ": cannot open: " + std::strerror(errno);
        return false;
    }
    text->clear();
    char buf[65536];
    size_t got;
    while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) {
        if ((long)(text->size() + got) > kMaxFileBytes) {
            std::fclose(f);
            *error = path + ": larger than " + std::to_string(kMaxFileBytes >> 20) + " MiB; " +
                     kFileKinds;
            return false;
        }
        text->append(buf, got);
    }
    const bool failed = std::ferror(f) != 0;
    std::fclose(f);
    if (failed) {
        *error = path + ": cannot read: " + std::strerror(errno);
        return false;
    }
    return true;
}

/* The characters of a YAML / JSON / XML scalar outside quotes. */
bool scalar_char(char c)
{
    return std::isalnum((unsigned char)c) || c == '_' || c == '.' || c == '+' || c == '-';
}

bool integer_literal(const std::string &tok)
{
    size_t i = (tok[0] == '+' || tok[0] == '-') ? 1 : 0;
    if (i >= tok.size())
        return false;
    const bool hex = tok.size() > i + 2 && tok[i] == '0' && (tok[i + 1] == 'x' || tok[i + 1] == 'X');
    for (size_t j = hex ? i + 2 : i; j < tok.size(); ++j)
        if (!(hex ? std::isxdigit((unsigned char)tok[j]) : std::isdigit((unsigned char)tok[j])))
            return false;
    return true;
}

/*
 * OpenCV's FileStorage keeps integers in 32 bits and converts a larger
 * literal without a word: 1000000000000 becomes -727379968, and
 * 9223372036854775808 becomes -1, in a key (width, version) and in a
 * matrix's data alike.  So every integer literal of the file, outside
 * quotes and comments, is checked here first.
 */
bool integers_fit(const std::string &path, const std::string &text, std::string *error)
{
    int line = 1;
    const size_t n = text.size();
    for (size_t i = 0; i < n;) {
        const char c = text[i];
        if (c == '\n') {
            line++, i++;
        } else if (c == '"' || c == '\'') {
            for (i++; i < n && text[i] != c; ++i) {
                if (text[i] == '\n')
                    line++;
                if (c == '"' && text[i] == '\\' && i + 1 < n)
                    i++;
            }
            i++;
        } else if (c == '#' && (i == 0 || std::isspace((unsigned char)text[i - 1]))) {
            while (i < n && text[i] != '\n')
                i++;
        } else if (text.compare(i, 4, "<!--") == 0) {
            for (i += 4; i < n && text.compare(i, 3, "-->") != 0; ++i)
                if (text[i] == '\n')
                    line++;
            i += 3;
        } else if (scalar_char(c)) {
            size_t j = i;
            while (j < n && scalar_char(text[j]))
                j++;
            const std::string tok = text.substr(i, j - i);
            if (integer_literal(tok)) {
                errno = 0;
                const long long v = std::strtoll(tok.c_str(), nullptr, 0);
                if (errno == ERANGE || v < INT32_MIN || v > INT32_MAX) {
                    size_t b = text.rfind('\n', i), e = text.find('\n', i);
                    b = b == std::string::npos ? 0 : b + 1;
                    std::string shown = text.substr(b, e == std::string::npos ? e : e - b);
                    while (!shown.empty() && std::isspace((unsigned char)shown.front()))
                        shown.erase(shown.begin());
                    *error = path + ": line " + std::to_string(line) + " (" + shown +
                             "): the integer " + tok + " is outside " + std::to_string(INT32_MIN) +
                             " .. " + std::to_string(INT32_MAX) +
                             ", which OpenCV's FileStorage would silently change (it keeps "
                             "integers in 32 bits); a matrix entry can be written as a real, "
                             "e.g. 1e12";
                    return false;
                }
            }
            i = j;
        } else {
            i++;
        }
    }
    return true;
}

/* What a file must be before OpenCV parses it: text, not empty, with
 * integers OpenCV can hold. */
bool check_text(const std::string &path, const std::string &text, std::string *error)
{
    if (text.empty()) {
        *error = path + ": is empty; " + kFileKinds;
        return false;
    }
    bool blank = true;
    for (size_t i = 0; i < text.size(); ++i) {
        const unsigned char c = (unsigned char)text[i];
        if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) {
            char hex[8];
            std::snprintf(hex, sizeof hex, "0x%02x", c);
            *error = path + ": is not a text file (byte " + hex + " at offset " +
                     std::to_string(i) + "); " + kFileKinds;
            return false;
        }
        blank = blank && std::isspace(c);
    }
    if (blank) {
        *error = path + ": holds only white space; " + kFileKinds;
        return false;
    }
    return integers_fit(path, text, error);
}

/* OpenCV's parse error without its source location: a parsing error
 * carries "file(line): problem" in its function field. */
std::string opencv_reason(const cv::Exception &e)
{
    std::string why = e.code == cv::Error::StsParseError ? e.func : e.err;
    while (!why.empty() && (why.back() == '\n' || why.back() == ' '))
        why.pop_back();
    return why.empty() ? e.msg : why;
}

} // namespace

bool load_calibration_file(const std::string &path, Calibration *out, std::string *error)
{
    out->clear();
    /* Read and checked here first: OpenCV would log its own "Can't open
     * file" line, assert on an empty file, and change large integers. */
    std::string text;
    if (!read_text(path, &text, error) || !check_text(path, text, error))
        return false;
    cv::FileStorage fs;
    try {
        if (!fs.open(path, cv::FileStorage::READ)) {
            *error = path + ": cannot open (missing, unreadable, or not YAML / JSON / XML)";
            return false;
        }
    } catch (const cv::Exception &e) {
        *error = path + ": is not YAML, JSON or XML that OpenCV can read: " + opencv_reason(e);
        return false;
    }
    const cv::FileNode rigs = fs["rigs"];
    if (rigs.isNone()) {
        *error = path + ": no key \"rigs\" at the top level";
        return false;
    }
    if (!rigs.isSeq() || rigs.size() == 0) {
        *error = path + ": key \"rigs\" is " + node_kind(rigs) + ", expected a sequence of rigs";
        return false;
    }
    if (rigs.size() > kMaxRigs) {
        *error = path + ": " + std::to_string(rigs.size()) + " rigs, at most " +
                 std::to_string(kMaxRigs);
        return false;
    }
    for (size_t i = 0; i < rigs.size(); ++i) {
        const cv::FileNode rn = rigs[(int)i];
        std::string where = path + ": rigs[" + std::to_string(i) + "]";
        ReadError err;
        if (!rn.isMap()) {
            *error = where + " is " + node_kind(rn) + ", expected a map of name, version, cameras";
            return false;
        }
        auto rig = std::make_shared<Rig>();
        if (!read_string(rn["name"], "name", &rig->name, &err)) {
            *error = where + ": key \"name\": " + err.problem;
            return false;
        }
        where = path + ": rig " + quoted(rig->name) + " (rigs[" + std::to_string(i) + "])";
        for (const std::string &k : rn.keys())
            if (k != "name" && k != "version" && k != "cameras") {
                *error =
                    where + ": key " + quoted(k) + ": is not a rig key (name, version, cameras)";
                return false;
            }
        if (rig->name.size() > kMaxNameLength) {
            *error =
                where + ": key \"name\": longer than " + std::to_string(kMaxNameLength) + " bytes";
            return false;
        }
        if (out->count(rig->name)) {
            *error = where + ": key \"name\": repeats an earlier rig's name";
            return false;
        }
        int version = 1;
        if (!rn["version"].isNone() && !read_int(rn["version"], "version", &version, &err)) {
            *error = where + ": key \"version\": " + err.problem;
            return false;
        }
        if (!version_ok(version, &err.problem)) {
            *error = where + ": key \"version\": " + err.problem;
            return false;
        }
        rig->version = version;
        const cv::FileNode cams = rn["cameras"];
        if (!cams.isSeq() || cams.size() == 0) {
            *error = where + ": key \"cameras\": is " + node_kind(cams) +
                     ", expected a sequence of cameras";
            return false;
        }
        if (cams.size() > (size_t)kMaxCamerasPerRig) {
            *error = where + ": key \"cameras\": " + std::to_string(cams.size()) +
                     " cameras, at most " + std::to_string(kMaxCamerasPerRig) +
                     " (keypoint messages index them with int8)";
            return false;
        }
        std::set<std::string> names;
        for (size_t j = 0; j < cams.size(); ++j) {
            const cv::FileNode cn = cams[(int)j];
            CameraSpec spec;
            std::string cam_where = where + ": cameras[" + std::to_string(j) + "]";
            if (cn.isMap() && cn["name"].isString() && !((std::string)cn["name"]).empty())
                cam_where = where + ": camera " + quoted((std::string)cn["name"]) + " (cameras[" +
                            std::to_string(j) + "])";
            if (!read_camera_spec(cn, &spec, &err)) {
                *error = cam_where + (err.key.empty() ? "" : ": key " + quoted(err.key)) + ": " +
                         err.problem;
                return false;
            }
            Camera cam;
            CameraProblem why;
            if (!make_camera(spec, &cam, &why)) {
                *error = cam_where + (why.key.empty() ? "" : ": key " + quoted(why.key)) + ": " +
                         why.problem;
                return false;
            }
            if (!names.insert(cam.name).second) {
                *error = cam_where + ": key \"name\": repeats an earlier camera's name";
                return false;
            }
            rig->cameras.push_back(std::move(cam));
        }
        rig->uid = next_rig_uid();
        (*out)[rig->name] = std::move(rig);
    }
    return true;
}

} // namespace optrid
