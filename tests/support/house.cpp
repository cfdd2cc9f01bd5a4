#include "house.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace optri_test
{

namespace
{

std::string view_file(const std::string &dir, const char *sub, int k, const char *ext)
{
    char name[64];
    std::snprintf(name, sizeof name, "/%s/house.%03d.%s", sub, k, ext);
    return dir + name;
}

std::ifstream open_or_throw(const std::string &path)
{
    std::ifstream in(path);
    if (!in)
        throw std::runtime_error("cannot open " + path);
    return in;
}

// Every non-empty line of path, split into numbers; each line must hold
// exactly `count` of them.
std::vector<std::vector<double>> read_rows(const std::string &path, size_t count)
{
    std::ifstream in = open_or_throw(path);
    std::vector<std::vector<double>> rows;
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
        ++line_no;
        std::istringstream ss(line);
        std::vector<double> row;
        double v;
        while (ss >> v)
            row.push_back(v);
        if (!ss.eof())
            throw std::runtime_error(path + ":" + std::to_string(line_no) + ": not a number");
        if (row.empty())
            continue;
        if (row.size() != count)
            throw std::runtime_error(path + ":" + std::to_string(line_no) + ": expected " +
                                     std::to_string(count) + " numbers, got " +
                                     std::to_string(row.size()));
        rows.push_back(row);
    }
    return rows;
}

} // namespace

std::vector<int> House::observed_views(size_t t) const
{
    std::vector<int> v;
    for (size_t k = 0; k < tracks[t].size(); ++k)
        if (tracks[t][k] >= 0)
            v.push_back(static_cast<int>(k));
    return v;
}

Eigen::Vector2d House::observation(size_t t, int v) const
{
    return corners[v][tracks[t][v]];
}

House load_house(const std::string &dir, int n_views)
{
    House h;
    for (int k = 0; k < n_views; ++k) {
        std::string path = view_file(dir, "3D", k, "P");
        auto rows = read_rows(path, 4);
        if (rows.size() != 3)
            throw std::runtime_error(path + ": expected 3 rows");
        Mat34 P;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c)
                P(r, c) = rows[r][c];
        h.P.push_back(P);

        Points2 pts;
        for (const auto &row : read_rows(view_file(dir, "2D", k, "corners"), 2))
            pts.emplace_back(row[0], row[1]);
        h.corners.push_back(pts);
    }
    std::string tpath = dir + "/2D/house.nview-corners";
    int line_no = 0;
    for (const auto &row : read_rows(tpath, static_cast<size_t>(n_views))) {
        ++line_no;
        std::vector<int> track;
        for (int k = 0; k < n_views; ++k) {
            int idx = static_cast<int>(row[k]);
            // NOTES.md: missing views are -1 (not '*' as README-2D says).
            if (idx != row[k] || idx < -1 || idx >= static_cast<int>(h.corners[k].size()))
                throw std::runtime_error(tpath + ": track " + std::to_string(line_no) +
                                         ": bad corner index for view " + std::to_string(k));
            track.push_back(idx);
        }
        h.tracks.push_back(track);
    }
    for (const auto &row : read_rows(dir + "/3D/house.p3d", 3))
        h.points.emplace_back(row[0], row[1], row[2]);
    if (h.points.size() != h.tracks.size())
        throw std::runtime_error(dir + "/3D/house.p3d: " + std::to_string(h.points.size()) +
                                 " points for " + std::to_string(h.tracks.size()) + " tracks");
    return h;
}

} // namespace optri_test
