/*
 * house.h -- loader for the Oxford VGG "Model House" sequence (real corners,
 * real cameras; see the data's NOTES.md).
 *
 * Files read from dir: 3D/house.00K.P (3 x 4 pixel matrices),
 * 2D/house.00K.corners (x y per line), 2D/house.nview-corners (one track
 * per line, one corner index per view, -1 where the point is not seen) and
 * 3D/house.p3d (the reference 3-D points, one per track).
 */
#ifndef OPTRI_TEST_HOUSE_H
#define OPTRI_TEST_HOUSE_H

#include <string>
#include <vector>

#include "camera.h"

namespace optri_test
{

struct House {
    std::vector<Mat34> P;                 // one per view
    std::vector<Points2> corners;         // per view
    std::vector<std::vector<int>> tracks; // per track: corner index per view, or -1
    std::vector<Eigen::Vector3d> points;  // reference 3-D point per track

    /* The views in which track t is observed, in view order. */
    std::vector<int> observed_views(size_t t) const;
    /* The pixel observation of track t in view v (which must observe it). */
    Eigen::Vector2d observation(size_t t, int v) const;
};

/* Reads the sequence; throws std::runtime_error naming the file and line on
 * a missing file or a malformed entry (including an out-of-range corner
 * index). */
House load_house(const std::string &dir, int n_views = 10);

} // namespace optri_test

#endif
