#include "needleplan/geometry/TriangleMesh.h"

#include "needleplan/geometry/Angles.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace needleplan
{
    std::size_t TriangleMesh::openEdges() const
    {
        std::map<std::pair<int, int>, int> uses;
        for (const Eigen::Vector3i &t : triangles)
            for (int k = 0; k < 3; ++k)
            {
                const int a = t[k], b = t[(k + 1) % 3];
                ++uses[{std::min(a, b), std::max(a, b)}];
            }
        return std::size_t(std::count_if(uses.begin(), uses.end(), [](const auto &e) { return e.second != 2; }));
    }

    AlignedBox TriangleMesh::bounds() const
    {
        AlignedBox box;
        if (vertices.empty())
            return box;
        box.min = box.max = vertices.front();
        for (const Eigen::Vector3d &v : vertices)
        {
            box.min = box.min.cwiseMin(v);
            box.max = box.max.cwiseMax(v);
        }
        return box;
    }

    double TriangleMesh::windingNumber(const Eigen::Vector3d &p) const
    {
        double solidAngle = 0.0;
        for (const Eigen::Vector3i &t : triangles)
        {
            const Eigen::Vector3d a = vertices[std::size_t(t[0])] - p;
            const Eigen::Vector3d b = vertices[std::size_t(t[1])] - p;
            const Eigen::Vector3d c = vertices[std::size_t(t[2])] - p;
            const double la = a.norm(), lb = b.norm(), lc = c.norm();
            const double numerator = a.dot(b.cross(c));
            const double denominator = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
            solidAngle += 2.0 * std::atan2(numerator, denominator);
        }
        return std::abs(solidAngle) / (4.0 * kPi);
    }
}  // namespace needleplan
