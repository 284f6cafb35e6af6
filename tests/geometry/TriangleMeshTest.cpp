// TriangleMesh::distanceTo against an independent dense sampling of each triangle, the
// degenerate triangles of segmentations included (two vertices at one point, three collinear).
#include "needleplan/geometry/TriangleMesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace needleplan;

namespace
{
    /** The least distance from \e p to triangle abc over a dense grid of its barycentric
        coordinates (its edges included): an upper bound within the grid's spacing. */
    double sampledDistance(const Eigen::Vector3d &p, const Eigen::Vector3d &a, const Eigen::Vector3d &b,
                           const Eigen::Vector3d &c, int steps = 400)
    {
        double least = std::numeric_limits<double>::infinity();
        for (int i = 0; i <= steps; ++i)
            for (int j = 0; i + j <= steps; ++j)
            {
                const double u = double(i) / steps, v = double(j) / steps;
                least = std::min(least, (a + u * (b - a) + v * (c - a) - p).norm());
            }
        return least;
    }

    TriangleMesh triangle(const Eigen::Vector3d &a, const Eigen::Vector3d &b, const Eigen::Vector3d &c)
    {
        TriangleMesh mesh;
        mesh.vertices = {a, b, c};
        mesh.triangles = {Eigen::Vector3i(0, 1, 2)};
        return mesh;
    }
}  // namespace

TEST(TriangleMesh, ATriangleWithTwoVerticesAtOnePointIsItsSegment)
{
    const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), p(0.5, 1, 0);
    // Every place of the repeated vertex: the distance is the segment's, 1.
    EXPECT_DOUBLE_EQ(triangle(a, a, b).distanceTo(p), 1.0);
    EXPECT_DOUBLE_EQ(triangle(a, b, a).distanceTo(p), 1.0);
    EXPECT_DOUBLE_EQ(triangle(b, a, a).distanceTo(p), 1.0);
    EXPECT_DOUBLE_EQ(triangle(a, b, b).distanceTo(p), 1.0);
    EXPECT_DOUBLE_EQ(triangle(a, a, a).distanceTo(p), p.norm());
}

TEST(TriangleMesh, DistancesMatchADenseSamplingOnRandomAndDegenerateTriangles)
{
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto point = [&] { return Eigen::Vector3d(u(rng), u(rng), u(rng)); };
    for (int trial = 0; trial < 300; ++trial)
    {
        Eigen::Vector3d a = point(), b = point(), c = point();
        if (trial % 3 == 1)
            b = a;  // two vertices at one point
        if (trial % 3 == 2)
            c = a + 0.37 * (b - a);  // three on one line
        const Eigen::Vector3d p = point();
        const double distance = triangle(a, b, c).distanceTo(p);
        ASSERT_TRUE(std::isfinite(distance)) << trial;
        const double sampled = sampledDistance(p, a, b, c);
        // Never above a point of the triangle, and within the grid's spacing of the nearest.
        EXPECT_LE(distance, sampled + 1e-12) << trial;
        EXPECT_GE(distance, sampled - 2.0 * 2.0 * std::sqrt(3.0) / 400) << trial;
    }
}
