/*
 * scenes.h -- the paper's two experiments and random rigs for the
 * global-minimum tests.
 *
 * The paper (section 10) gives no numbers for its camera placement; ours
 * are stated in bindings/python/src/optri/experiments/scenes.py.  Both
 * paper scenes use 1000 x 1000 images, f = 600 px, principal point at the
 * centre.
 */
#ifndef OPTRI_TEST_SCENES_H
#define OPTRI_TEST_SCENES_H

#include <string>
#include <vector>

#include "camera.h"
#include "random.h"

namespace optri_test
{

struct Scene {
    std::vector<Mat34> P;
    std::vector<Eigen::Vector3d> X; // the true points
    double width = 1000.0;
    double height = 1000.0;
};

/*
 * The paper's experiments (a) and (b): a planar grid seen by three cameras
 * with collinear centres, and a curved grid seen by three cameras around
 * it.  Read from the one definition of the scenes,
 * bindings/python/src/optri/experiments/scenes.txt (the geometry is stated
 * in scenes.py beside it), which python -m optri.experiments runs too; a
 * file that cannot be read aborts the test with its path.
 */
Scene paper_scene(const std::string &name); /* "planar" or "curved" */
Scene planar_grid_scene();
Scene curved_grid_scene();

/* Noise-free projections of X through every camera of P. */
Points2 project_all(const std::vector<Mat34> &P, const Eigen::Vector3d &X);

/* Projections plus independent N(0, sigma^2) noise on each coordinate. */
Points2 noisy_projections(Rng &rng, const std::vector<Mat34> &P, const Eigen::Vector3d &X,
                          double sigma);

/* Kinds of random rig. */
enum class Family {
    generic,         // cameras 3..8 units from a unit-size scene, converging
    short_baseline,  // centres within 0.3 .. 3 % of the viewing distance
    collinear,       // centres on one line, sideways to the viewing direction
    trifocal_plane,  // the point within 1e-4 .. 1e-2 of the plane of the centres
    skewed,          // strong skew, aspect 0.5 .. 2, off-centre principal point
    forward_motion,  // centres on one line, point within 1 degree of it
    identical_pair,  // a generic rig whose camera 1 is an exact copy of camera 0
    nearly_parallel, // parallel optical axes, centres within b, the point 20..200 b away
    near_epipole,    // observations 1e-12 .. 1e-3 px from an epipole (see below)
    affine,          // every camera affine (weak perspective, last row 0 0 0 d)
    mixed            // affine and perspective cameras, at least one of each
};

const char *family_name(Family f);

/* One random noisy triangulation problem. */
struct Config {
    std::vector<Mat34> P;
    Eigen::Vector3d X_true;
    Points2 x; // observed pixels
    double sigma = 0.0;
    double epipole_px = 0.0; // near_epipole: the distance used (px), else 0
};

/* A random rig of n_views cameras of the given family, a point, and noisy
 * observations with sigma log-uniform on [sigma_lo, sigma_hi] px.
 *
 * near_epipole: views 0 and 1 in forward motion (view 1 ahead of view 0,
 * both looking down the line of their centres), and one of
 *  - the point on that line ahead of both, so that it images on both
 *    epipoles (the focus of expansion), observed 1e-12 .. 1e-3 px from it
 *    in view 0 and, by a coin, also in view 1 or with noise there;
 *  - two views only: view 1 observed 1e-12 .. 1e-3 px from its epipole, the
 *    image of camera 0's centre, and view 0 anywhere in its image: the
 *    optimum is a point next to camera 0's centre (X_true is that centre).
 * Views 2 and up look at the point on the line from the side, with noise:
 * they fix what the first two cannot. */
Config random_config(Rng &rng, int n_views, Family family, double sigma_lo = 0.1,
                     double sigma_hi = 10.0);

} // namespace optri_test

#endif
