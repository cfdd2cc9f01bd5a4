/*
 * calibration_test.cpp -- the calibration file (OpenCV FileStorage, YAML
 * and JSON) and rig_calibration_t messages: what loads, what it becomes
 * (P = K [R | t] checked against Eigen), and for every way a file can be
 * wrong, a message that names the file, the rig, the camera, the key and
 * the problem.
 */
#include <cmath>
#include <cstdio>
#include <string>
#include <sys/stat.h>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "calibration.hpp"
#include "messages.hpp"

#include "check_util.h"

using namespace optrid_test;

namespace
{

std::string work_dir()
{
    std::string d = OPTRID_TEST_WORK_DIR;
    std::string cmd = "mkdir -p '" + d + "'";
    if (std::system(cmd.c_str()) != 0)
        throw std::runtime_error("cannot create " + d);
    return d;
}

/* A file with one rig "r1" holding camera "c0" (good), then `camera`. */
std::string one_camera_file(const std::string &name, const std::string &camera)
{
    std::string path = work_dir() + "/" + name;
    write_file(path, "%YAML:1.0\n---\nrigs:\n  - name: r1\n    cameras:\n"
                     "      - { name: c0, P: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 5] }\n"
                     "      - " +
                         camera + "\n");
    return path;
}

const char *kGoodK = "K: [500, 0, 320, 0, 500, 240, 0, 0, 1]";
const char *kGoodR = "R: [1, 0, 0, 0, 1, 0, 0, 0, 1]";
const char *kGoodT = "t: [0.5, 0, 5]";

/* Load path; the load must fail with a message holding every fragment. */
void expect_error(const std::string &path, const std::vector<std::string> &fragments)
{
    optrid::Calibration cal;
    std::string error;
    ck_assert_msg(!optrid::load_calibration_file(path, &cal, &error), "%s loaded", path.c_str());
    for (const std::string &f : fragments)
        ck_assert_msg(error.find(f) != std::string::npos, "error \"%s\" lacks \"%s\"",
                      error.c_str(), f.c_str());
}

void expect_camera_error(const std::string &tag, const std::string &camera, const std::string &key,
                         const std::string &problem)
{
    std::string path = one_camera_file(tag + ".yaml", camera);
    expect_error(path, {path, "rig \"r1\"", "cameras[1]", "key \"" + key + "\"", problem});
}

} // namespace

START_TEST(yaml_rig_loads_with_P_equal_to_K_R_t)
{
    auto cams = test_cameras();
    std::string path = work_dir() + "/rig.yaml";
    write_file(path, test_rig_yaml("six", cams, 9));
    optrid::Calibration cal;
    std::string error;
    ck_assert_msg(optrid::load_calibration_file(path, &cal, &error), "%s", error.c_str());
    ck_assert_int_eq((int)cal.size(), 1);
    const optrid::Rig &rig = *cal.at("six");
    ck_assert_int_eq(rig.version, 9);
    ck_assert_int_eq((int)rig.cameras.size(), (int)cams.size());
    for (size_t i = 0; i < cams.size(); ++i) {
        const optrid::Camera &c = rig.cameras[i];
        Eigen::Matrix<double, 3, 4> P = cams[i].P();
        double scale = P.norm();
        for (int r = 0; r < 3; ++r)
            for (int k = 0; k < 4; ++k)
                ck_assert_msg(std::fabs(c.P[r][k] - P(r, k)) <= 1e-14 * scale,
                              "camera %zu P(%d,%d) %.17g vs %.17g", i, r, k, c.P[r][k], P(r, k));
        ck_assert_str_eq(c.name.c_str(), cams[i].name.c_str());
        ck_assert_int_eq(c.width, 1000);
        ck_assert_int_eq(c.height, 800);
        ck_assert(c.has_K == !cams[i].p_only);
        ck_assert(c.D == cams[i].D);
    }
}
END_TEST

START_TEST(json_and_flat_sequences_and_rodrigues_load_the_same_camera)
{
    auto cams = test_cameras();
    const TestCamera &c = cams[1];
    cv::Matx33d R;
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k)
            R(r, k) = c.R(r, k);
    cv::Vec3d rvec;
    cv::Rodrigues(R, rvec);
    char buf[4096];
    std::snprintf(buf, sizeof buf,
                  "{\n \"rigs\": [ { \"name\": \"j\", \"version\": 3, \"cameras\": [\n"
                  "  { \"name\": \"a\",\n"
                  "    \"K\": { \"type_id\": \"opencv-matrix\", \"rows\": 3, \"cols\": 3, "
                  "\"dt\": \"d\",\n"
                  "           \"data\": [ %.17g, %.17g, %.17g, %.17g, %.17g, %.17g, 0, 0, 1 ] },\n"
                  "    \"R\": [ %.17g, %.17g, %.17g ],\n"
                  "    \"t\": [ %.17g, %.17g, %.17g ],\n"
                  "    \"D\": [ %.17g, %.17g, %.17g, %.17g, %.17g ] } ] } ]\n}\n",
                  c.K(0, 0), c.K(0, 1), c.K(0, 2), c.K(1, 0), c.K(1, 1), c.K(1, 2), rvec[0],
                  rvec[1], rvec[2], c.t(0), c.t(1), c.t(2), c.D[0], c.D[1], c.D[2], c.D[3], c.D[4]);
    std::string path = work_dir() + "/rig.json";
    write_file(path, buf);
    optrid::Calibration cal;
    std::string error;
    ck_assert_msg(optrid::load_calibration_file(path, &cal, &error), "%s", error.c_str());
    const optrid::Camera &got = cal.at("j")->cameras[0];
    ck_assert_int_eq(cal.at("j")->version, 3);
    Eigen::Matrix<double, 3, 4> P = c.P();
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 4; ++k)
            ck_assert_msg(std::fabs(got.P[r][k] - P(r, k)) <= 1e-12 * P.norm(),
                          "P(%d,%d) %.17g vs %.17g", r, k, got.P[r][k], P(r, k));
    ck_assert(got.D == c.D);
    ck_assert_int_eq(got.width, 0); /* not given */
}
END_TEST

START_TEST(the_house_rig_in_the_repository_loads)
{
    optrid::Calibration cal;
    std::string error;
    ck_assert_msg(optrid::load_calibration_file(OPTRID_HOUSE_RIG, &cal, &error), "%s",
                  error.c_str());
    ck_assert_int_eq((int)cal.at("house")->cameras.size(), 10);
    ck_assert_str_eq(cal.at("house")->cameras[3].name.c_str(), "view3");
}
END_TEST

START_TEST(file_level_errors_name_the_file_and_the_problem)
{
    std::string d = work_dir();
    expect_error(d + "/does-not-exist.yaml",
                 {"does-not-exist.yaml", "cannot open", "No such file"});
    write_file(d + "/broken.yaml", "%YAML:1.0\n---\nrigs: [ { name: a, cameras: [ \n");
    expect_error(d + "/broken.yaml", {"broken.yaml"});
    write_file(d + "/norigs.yaml", "%YAML:1.0\n---\ncams: 3\n");
    expect_error(d + "/norigs.yaml", {"norigs.yaml", "no key \"rigs\""});
    write_file(d + "/rigsmap.yaml", "%YAML:1.0\n---\nrigs: { name: a }\n");
    expect_error(d + "/rigsmap.yaml", {"rigsmap.yaml", "\"rigs\"", "sequence"});
    write_file(d + "/noname.yaml", "%YAML:1.0\n---\nrigs:\n  - cameras: []\n");
    expect_error(d + "/noname.yaml", {"noname.yaml", "rigs[0]", "key \"name\""});
    write_file(d + "/rigkey.yaml", "%YAML:1.0\n---\nrigs:\n  - { name: a, camera: [] }\n");
    expect_error(d + "/rigkey.yaml", {"rig \"a\"", "key \"camera\"", "not a rig key"});
    write_file(d + "/nocams.yaml", "%YAML:1.0\n---\nrigs:\n  - { name: a, cameras: [] }\n");
    expect_error(d + "/nocams.yaml", {"rig \"a\"", "key \"cameras\""});
    write_file(d + "/duprig.yaml",
               "%YAML:1.0\n---\nrigs:\n"
               "  - { name: a, cameras: [ { name: c, P: [1,0,0,0,0,1,0,0,0,0,1,0] } ] }\n"
               "  - { name: a, cameras: [ { name: c, P: [1,0,0,0,0,1,0,0,0,0,1,0] } ] }\n");
    expect_error(d + "/duprig.yaml", {"rig \"a\" (rigs[1])", "repeats"});
    write_file(
        d + "/version.yaml",
        "%YAML:1.0\n---\nrigs:\n"
        "  - { name: a, version: x, cameras: [ { name: c, P: [1,0,0,0,0,1,0,0,0,0,1,0] } ] }\n");
    expect_error(d + "/version.yaml", {"rig \"a\"", "key \"version\"", "integer"});
}
END_TEST

START_TEST(camera_errors_name_rig_camera_key_and_problem)
{
    std::string K = kGoodK, R = kGoodR, t = kGoodT;
    expect_camera_error("unknown", "{ name: c1, " + K + ", " + R + ", " + t + ", dist: [0,0,0,0] }",
                        "dist", "not a camera key");
    expect_camera_error("noK", "{ name: c1, " + R + ", " + t + " }", "K", "missing");
    expect_camera_error("noR", "{ name: c1, " + K + ", " + t + " }", "R", "missing");
    expect_camera_error("not", "{ name: c1, " + K + ", " + R + " }", "t", "missing");
    expect_camera_error("Kshape", "{ name: c1, K: [1, 2, 3, 4], " + R + ", " + t + " }", "K",
                        "has 4 numbers, expected 3x3");
    expect_camera_error("Kmatrix",
                        "{ name: c1, K: !!opencv-matrix { rows: 3, cols: 4, dt: d, data: "
                        "[1,0,0,0,0,1,0,0,0,0,1,0] }, " +
                            R + ", " + t + " }",
                        "K", "is 3x4, expected 3x3");
    expect_camera_error(
        "Klower", "{ name: c1, K: [500, 0, 320, 1, 500, 240, 0, 0, 1], " + R + ", " + t + " }", "K",
        "upper triangular");
    expect_camera_error(
        "Kfocal", "{ name: c1, K: [-500, 0, 320, 0, 500, 240, 0, 0, 1], " + R + ", " + t + " }",
        "K", "focal length");
    expect_camera_error("Kskew",
                        "{ name: c1, K: [500, 2, 320, 0, 500, 240, 0, 0, 1], " + R + ", " + t +
                            ", D: [-0.2, 0.05, 0, 0] }",
                        "K", "skew");
    expect_camera_error("Rnot",
                        "{ name: c1, " + K + ", R: [1, 0.1, 0, 0, 1, 0, 0, 0, 1], " + t + " }", "R",
                        "not a rotation");
    expect_camera_error("Rshape", "{ name: c1, " + K + ", R: [1, 0, 0, 0, 1, 0], " + t + " }", "R",
                        "expected 3x3 or 3x1 or 1x3");
    expect_camera_error("tshape", "{ name: c1, " + K + ", " + R + ", t: [1, 2] }", "t",
                        "expected 3x1 or 1x3");
    expect_camera_error("Dcount", "{ name: c1, " + K + ", " + R + ", " + t + ", D: [1,2,3,4,5,6] }",
                        "D", "6 coefficients");
    expect_camera_error("Dnan", "{ name: c1, " + K + ", " + R + ", " + t + ", D: [.nan, 0, 0, 0] }",
                        "D", "NaN");
    expect_camera_error("Dtext", "{ name: c1, " + K + ", " + R + ", " + t + ", D: [a, 0, 0, 0] }",
                        "D", "where a number belongs");
    expect_camera_error("PandK", "{ name: c1, P: [1,0,0,0,0,1,0,0,0,0,1,0], " + K + " }", "P",
                        "either P or K");
    expect_camera_error("Prank", "{ name: c1, P: [1,0,0,0,2,0,0,0,3,0,0,0] }", "P", "rank");
    expect_camera_error("Pnan", "{ name: c1, P: [1,0,0,0,0,1,0,0,0,0,1,.inf] }", "P", "NaN or Inf");
    expect_camera_error("width", "{ name: c1, width: -3, P: [1,0,0,0,0,1,0,0,0,0,1,0] }", "width",
                        "negative");
    expect_camera_error("dupname", "{ name: c0, P: [1,0,0,0,0,1,0,0,0,0,1,0] }", "name", "repeats");
    /* The camera is named in the message when it has a name. */
    std::string path = one_camera_file("named.yaml", "{ name: side, " + R + ", " + t + " }");
    expect_error(path, {"camera \"side\" (cameras[1])", "key \"K\""});
}
END_TEST

START_TEST(a_left_handed_world_frame_is_accepted)
{
    /* det R = -1: a mirrored world, like the Model House's. */
    std::string path =
        one_camera_file("mirror.yaml", std::string("{ name: m, ") + kGoodK +
                                           ", R: [1, 0, 0, 0, 1, 0, 0, 0, -1], " + kGoodT + " }");
    optrid::Calibration cal;
    std::string error;
    ck_assert_msg(optrid::load_calibration_file(path, &cal, &error), "%s", error.c_str());
}
END_TEST

START_TEST(rig_messages_become_rigs_and_errors_name_the_camera)
{
    auto cams = test_cameras();
    auto m = test_rig_message("live", cams, 5);
    auto b = encode(m);
    optrid::RigCalibrationFields f;
    std::string error;
    ck_assert(optrid::parse_rig_calibration(b.data(), b.size(), optrid::calibration_limits(), &f,
                                            &error));
    std::shared_ptr<const optrid::Rig> rig;
    ck_assert_msg(optrid::rig_from_message(f, &rig, &error), "%s", error.c_str());
    ck_assert_int_eq(rig->version, 5);
    for (size_t i = 0; i < cams.size(); ++i) {
        Eigen::Matrix<double, 3, 4> P = cams[i].P();
        for (int r = 0; r < 3; ++r)
            for (int k = 0; k < 4; ++k)
                ck_assert(std::fabs(rig->cameras[i].P[r][k] - P(r, k)) <= 1e-14 * P.norm());
    }
    /* A bad camera: its index, its name, the key. */
    f.cameras[2].R[0][1] = 0.3;
    ck_assert(!optrid::rig_from_message(f, &rig, &error));
    ck_assert_msg(error.find("rig \"live\"") != std::string::npos &&
                      error.find("camera \"strong\" (cameras[2])") != std::string::npos &&
                      error.find("key \"R\"") != std::string::npos,
                  "error: %s", error.c_str());
    f.cameras[2].R[0][1] = cams[2].R(0, 1);
    f.cameras[4].distortion.resize(6, 0.0);
    ck_assert(!optrid::rig_from_message(f, &rig, &error));
    ck_assert_msg(error.find("key \"distortion\"") != std::string::npos, "error: %s",
                  error.c_str());
    f.cameras.clear();
    ck_assert(!optrid::rig_from_message(f, &rig, &error));
    ck_assert_msg(error.find("no cameras") != std::string::npos, "error: %s", error.c_str());
}
END_TEST

START_TEST(each_rig_object_has_its_own_uid)
{
    auto cams = test_cameras();
    auto b = encode(test_rig_message("u", cams, 1));
    optrid::RigCalibrationFields f;
    std::string error;
    optrid::parse_rig_calibration(b.data(), b.size(), optrid::calibration_limits(), &f, &error);
    std::shared_ptr<const optrid::Rig> a, c;
    ck_assert(optrid::rig_from_message(f, &a, &error));
    ck_assert(optrid::rig_from_message(f, &c, &error));
    ck_assert(a->uid != c->uid);
    ck_assert(optrid::same_rig(*a, *c));
    f.version = 2;
    ck_assert(optrid::rig_from_message(f, &c, &error));
    ck_assert(!optrid::same_rig(*a, *c));
}
END_TEST

START_TEST(files_that_are_not_text_or_hold_integers_opencv_would_change_are_refused)
{
    std::string d = work_dir();
    write_file(d + "/empty.yaml", "");
    expect_error(d + "/empty.yaml", {"empty.yaml", "is empty", "YAML"});
    write_file(d + "/blank.yaml", "  \n\t\n");
    expect_error(d + "/blank.yaml", {"blank.yaml", "only white space"});
    write_file(d + "/binary.yaml", std::string("%YAML:1.0\n\x01\x02garbage", 16));
    expect_error(d + "/binary.yaml", {"binary.yaml", "not a text file", "0x01", "offset 10"});
    write_file(d + "/garbage.yaml", "this is not a calibration { [\n");
    expect_error(d + "/garbage.yaml", {"garbage.yaml", "YAML, JSON or XML"});
    /* OpenCV keeps integers in 32 bits: 1e12 as an integer would come back
     * as -727379968, and 2^63 as -1 (the version that means "no rig"). */
    std::string path = one_camera_file("wide.yaml", std::string("{ name: c1, width: 1000000000000, ") +
                                                        kGoodK + ", " + kGoodR + ", " + kGoodT +
                                                        " }");
    expect_error(path, {path, "line 7", "the integer 1000000000000 is outside", "32 bits"});
    write_file(d + "/v63.yaml",
               "%YAML:1.0\n---\nrigs:\n"
               "  - { name: a, version: 9223372036854775808, cameras: [ { name: c, P: "
               "[1,0,0,0,0,1,0,0,0,0,1,0] } ] }\n");
    expect_error(d + "/v63.yaml", {"line 4", "9223372036854775808 is outside"});
    write_file(d + "/v23.yaml",
               "%YAML:1.0\n---\nrigs:\n"
               "  - { name: a, version: 1e23, cameras: [ { name: c, P: "
               "[1,0,0,0,0,1,0,0,0,0,1,0] } ] }\n");
    expect_error(d + "/v23.yaml", {"rig \"a\"", "key \"version\"", "integer"});
    write_file(d + "/vneg.yaml",
               "%YAML:1.0\n---\nrigs:\n"
               "  - { name: a, version: -1, cameras: [ { name: c, P: "
               "[1,0,0,0,0,1,0,0,0,0,1,0] } ] }\n");
    expect_error(d + "/vneg.yaml", {"rig \"a\"", "version -1 is negative"});
    /* A large value written as a real is fine where a real is meant. */
    std::string real = one_camera_file("real.yaml", std::string("{ name: c1, ") +
                                                        "K: [1e12, 0, 320, 0, 1e12, 240, 0, 0, 1], " +
                                                        kGoodR + ", " + kGoodT + " }");
    optrid::Calibration cal;
    std::string error;
    ck_assert_msg(optrid::load_calibration_file(real, &cal, &error), "%s", error.c_str());
}
END_TEST

START_TEST(a_live_update_needs_a_higher_version_unless_it_repeats_the_rig)
{
    auto cams = test_cameras();
    optrid::RigCalibrationFields f;
    std::string error;
    auto rig_of = [&](int64_t version, double shift) {
        auto m = test_rig_message("live", cams, version);
        m.cameras[1].t[0] += shift;
        auto b = encode(m);
        ck_assert(optrid::parse_rig_calibration(b.data(), b.size(), optrid::calibration_limits(),
                                                &f, &error));
        std::shared_ptr<const optrid::Rig> r;
        ck_assert_msg(optrid::rig_from_message(f, &r, &error), "%s", error.c_str());
        return r;
    };
    auto current = rig_of(5, 0.0);
    bool repeat = true;
    std::string why;
    ck_assert(optrid::check_update(*current, *rig_of(6, 0.3), &repeat, &why) && !repeat);
    ck_assert(optrid::check_update(*current, *rig_of(5, 0.0), &repeat, &why) && repeat);
    ck_assert(!optrid::check_update(*current, *rig_of(5, 0.3), &repeat, &why));
    ck_assert_msg(why.find("version 5 is in use with other cameras") != std::string::npos, "%s",
                  why.c_str());
    ck_assert(!optrid::check_update(*current, *rig_of(4, 0.0), &repeat, &why));
    ck_assert_msg(why.find("version 4 is older than the version in use, 5") != std::string::npos,
                  "%s", why.c_str());
    /* A negative version in a message is refused as in a file. */
    auto m = test_rig_message("live", cams, -1);
    auto b = encode(m);
    ck_assert(optrid::parse_rig_calibration(b.data(), b.size(), optrid::calibration_limits(), &f,
                                            &error));
    std::shared_ptr<const optrid::Rig> r;
    ck_assert(!optrid::rig_from_message(f, &r, &error) ||
              !optrid::version_ok(r->version, &why));
}
END_TEST

int main()
{
    Suite *s = suite_create("optrid calibration");
    TCase *tc = optri_test::make_tcase("calibration");
    tcase_add_test(tc, yaml_rig_loads_with_P_equal_to_K_R_t);
    tcase_add_test(tc, json_and_flat_sequences_and_rodrigues_load_the_same_camera);
    tcase_add_test(tc, the_house_rig_in_the_repository_loads);
    tcase_add_test(tc, file_level_errors_name_the_file_and_the_problem);
    tcase_add_test(tc, camera_errors_name_rig_camera_key_and_problem);
    tcase_add_test(tc, a_left_handed_world_frame_is_accepted);
    tcase_add_test(tc, rig_messages_become_rigs_and_errors_name_the_camera);
    tcase_add_test(tc, each_rig_object_has_its_own_uid);
    tcase_add_test(tc, files_that_are_not_text_or_hold_integers_opencv_would_change_are_refused);
    tcase_add_test(tc, a_live_update_needs_a_higher_version_unless_it_repeats_the_rig);
    suite_add_tcase(s, tc);
    return optri_test::run_suite(s);
}
