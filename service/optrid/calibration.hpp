/*
 * calibration.hpp -- the rigs optrid serves: cameras read from an OpenCV
 * FileStorage file (YAML or JSON) at start-up, or from an
 * optri.rig_calibration_t message at run time, checked by one set of rules.
 *
 * A Calibration is an immutable snapshot (name -> rig).  An update makes a
 * new snapshot with one rig replaced; every message holds the snapshot that
 * was current when it was received, so a change takes effect exactly at a
 * message boundary and in-flight work keeps the rig it started with.
 */
#ifndef OPTRID_CALIBRATION_HPP
#define OPTRID_CALIBRATION_HPP

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "wire.hpp"

namespace optrid
{

/* Limits that keep a hostile calibration message from costing unbounded
 * memory.  Cameras are indexed by int8 in keypoint_triplets_t, so a rig
 * never needs more than 128; OpenCV's lens model has at most 14
 * coefficients. */
constexpr int32_t kMaxCamerasPerRig = 128;
constexpr int32_t kMaxDistortion = 14;
constexpr size_t kMaxRigs = 1024;
constexpr size_t kMaxNameLength = 255;

/* One camera, ready to use. */
struct Camera {
    std::string name;
    int32_t width = 0, height = 0; /* 0: not given */
    /* Pixel projection of undistorted pixels: x ~ P (X, 1). */
    double P[3][4] = {};
    /* Given by K, R, t (not by P alone). */
    bool has_K = false;
    double K[3][3] = {};
    double R[3][3] = {};
    double t[3] = {};
    /* OpenCV order k1 k2 p1 p2 [k3 ...]; empty when the lens has no
     * distortion (none given, or all zero), and keypoints are used as they
     * come. */
    std::vector<double> D;
};

struct Rig {
    std::string name;
    int64_t version = 0;
    std::vector<Camera> cameras;
    /* Unique per Rig object in this process: the core-rig cache key, so a
     * replaced rig never shares cache entries with its successor. */
    uint64_t uid = 0;
};

using Calibration = std::map<std::string, std::shared_ptr<const Rig>>;

/* A camera as given, before the checks: either P, or K, R, t and an
 * optional distortion. */
struct CameraSpec {
    std::string name;
    int32_t width = 0, height = 0;
    bool has_P = false;
    double P[3][4] = {};
    bool has_K = false, has_R = false, has_t = false;
    double K[3][3] = {};
    double R[3][3] = {}; /* a rotation matrix (a Rodrigues vector is converted by the reader) */
    double t[3] = {};
    std::vector<double> D;
};

/* What is wrong with a camera: the key and the problem. */
struct CameraProblem {
    std::string key;     /* e.g. "K", or "" for the camera as a whole */
    std::string problem; /* e.g. "is not upper triangular with K[2] = (0, 0, 1)" */
};

/*
 * The one set of rules for a camera, shared by the file and the channel:
 * either P (3x4, finite, rank 3) or K, R, t (K upper triangular with
 * positive focal lengths and last row 0 0 1, no skew when there is
 * distortion, R orthonormal, all finite, K [R | t] of rank 3), a
 * distortion of 0, 4, 5, 8, 12 or 14 finite coefficients, width and height
 * >= 0, a name.  Whether P has rank 3 is the core's rule (optri_rig_init).
 * @return true with *out filled in, or false with *why.
 */
bool make_camera(const CameraSpec &spec, Camera *out, CameraProblem *why);

/* New Rig objects get a fresh uid from here. */
uint64_t next_rig_uid();

/*
 * Read a calibration file.  On failure *error names the file, the rig, the
 * camera, the key and the problem, e.g.
 *   rigs.yaml: rig "house" (rigs[0]): camera "cam1" (cameras[1]): key "K":
 *   not upper triangular with K[2] = (0, 0, 1)
 */
bool load_calibration_file(const std::string &path, Calibration *out, std::string *error);

/*
 * Turn a decoded rig_calibration_t into a rig; on failure *error names the
 * rig, the camera (index and name), the key and the problem.
 */
bool rig_from_message(const RigCalibrationFields &msg, std::shared_ptr<const Rig> *out,
                      std::string *error);

/* Limits for parse_rig_calibration(). */
CalibrationLimits calibration_limits();

/* The rule for a rig's version, from a file or a message: 0 or more (an
 * answer's calibration_version -1 means "no rig used").  false with *why. */
bool version_ok(int64_t version, std::string *why);

/*
 * Whether a live update may replace the calibration in use of the same rig:
 *   - a higher version: yes;
 *   - the same version with the same cameras: a repeat (*repeat = true),
 *     which changes nothing and keeps the cached core rigs;
 *   - the same version with other cameras, or a lower version: no, with
 *     *why naming the rule (two geometries must never answer as one
 *     version, and an old calibration must not come back).
 */
bool check_update(const Rig &current, const Rig &update, bool *repeat, std::string *why);

/* Two rigs hold the same name and cameras (geometry, lens, image size). */
bool same_cameras(const Rig &a, const Rig &b);

/* The same cameras and the same version. */
bool same_rig(const Rig &a, const Rig &b);

} // namespace optrid

#endif
