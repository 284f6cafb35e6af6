#include "needleplan/geometry/TriangleMesh.h"

#include "needleplan/geometry/Angles.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

namespace needleplan
{
    namespace
    {
        /** The point nearest \e p on the edges of triangle abc: for a flat one, whose interior
            has no point its edges lack. */
        Eigen::Vector3d closestOnEdges(const Eigen::Vector3d &p, const Eigen::Vector3d &a, const Eigen::Vector3d &b,
                                       const Eigen::Vector3d &c)
        {
            Eigen::Vector3d best = a;
            for (const auto &[from, to] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}})
            {
                const Eigen::Vector3d edge = to - from;
                const double squared = edge.squaredNorm();
                const double t = squared > 0.0 ? std::clamp((p - from).dot(edge) / squared, 0.0, 1.0) : 0.0;
                const Eigen::Vector3d q = from + t * edge;
                if ((q - p).squaredNorm() < (best - p).squaredNorm())
                    best = q;
            }
            return best;
        }

        /** The point of triangle abc nearest \e p (Ericson, Real-Time Collision Detection 5.1.5). */
        Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d &p, const Eigen::Vector3d &a, const Eigen::Vector3d &b,
                                          const Eigen::Vector3d &c)
        {
            // Ericson's divisions are by the squared edges and the squared area: a triangle with
            // two vertices at one point (segmentations have them) would divide 0 by 0.
            if (a == b || b == c || c == a)
                return closestOnEdges(p, a, b, c);
            const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
            const double d1 = ab.dot(ap), d2 = ac.dot(ap);
            if (d1 <= 0.0 && d2 <= 0.0)
                return a;
            const Eigen::Vector3d bp = p - b;
            const double d3 = ab.dot(bp), d4 = ac.dot(bp);
            if (d3 >= 0.0 && d4 <= d3)
                return b;
            const double vc = d1 * d4 - d3 * d2;
            if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
                return a + d1 / (d1 - d3) * ab;
            const Eigen::Vector3d cp = p - c;
            const double d5 = ab.dot(cp), d6 = ac.dot(cp);
            if (d6 >= 0.0 && d5 <= d6)
                return c;
            const double vb = d5 * d2 - d1 * d6;
            if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
                return a + d2 / (d2 - d6) * ac;
            const double va = d3 * d6 - d5 * d4;
            if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
                return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
            const double denominator = va + vb + vc;
            if (!(denominator > 0.0))  // a flat triangle
                return closestOnEdges(p, a, b, c);
            return a + (vb / denominator) * ab + (vc / denominator) * ac;
        }
    }  // namespace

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

    double TriangleMesh::distanceTo(const Eigen::Vector3d &p) const
    {
        double least = std::numeric_limits<double>::infinity();
        for (const Eigen::Vector3i &t : triangles)
        {
            const Eigen::Vector3d &a = vertices[std::size_t(t[0])];
            const Eigen::Vector3d &b = vertices[std::size_t(t[1])];
            const Eigen::Vector3d &c = vertices[std::size_t(t[2])];
            least = std::min(least, (closestOnTriangle(p, a, b, c) - p).norm());
        }
        return least;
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
