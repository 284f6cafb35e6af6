// The FCL layer: capsule chains never miss a collision and raise false alarms only within the
// tolerance (spheres against the exact arc distance, boxes against a dense sampling), meshes
// behave as the solids they bound, and mesh files are loaded or refused with a clear error.
#include "needleplan/geometry/Angles.h"
#include "needleplan/plan/MeshReader.h"
#include "needleplan/validity/FclArcValidator.h"
#include "needleplan/validity/ObstacleEnvironment.h"
#include "support/RandomGeometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

using namespace needleplan;
using testing_support::RandomGeometry;

namespace
{
    std::string dataPath(const std::string &name)
    {
        return std::string(NEEDLEPLAN_SOURCE_DIR) + "/tests/data/" + name;
    }

    /** Signed distance from p to a box (negative inside). */
    double boxDistance(const Eigen::Vector3d &p, const AlignedBox &box)
    {
        const Eigen::Vector3d outside = (box.min - p).cwiseMax(p - box.max).cwiseMax(0.0);
        if (outside.norm() > 0)
            return outside.norm();
        return -((p - box.min).cwiseMin(box.max - p)).minCoeff();
    }

    /** The least sampled signed distance from the arc to the box, and the sampling spacing. */
    std::pair<double, double> sampledBoxClearance(const Arc &arc, const AlignedBox &box)
    {
        const int samples = 20000;
        double least = 1e300;
        for (int i = 0; i <= samples; ++i)
            least = std::min(least, boxDistance(arc.pointAt(arc.angle * i / samples), box));
        return {least, arc.length() / samples};
    }
}  // namespace

TEST(FclArcValidator, SpheresAgreeWithTheExactArcDistance)
{
    RandomGeometry random(51);
    const double tolerance = 1e-3;
    int collisions = 0, alarms = 0;
    for (int i = 0; i < 2000; ++i)
    {
        const Arc arc = random.arc(1.5 * kPi);
        const double needle = i % 2 == 0 ? 0.0 : random.uniform(0.0, 0.05);
        const double r = random.uniform(0.05, 0.5);
        // Centres at a clearance within a few tolerances of zero, on either side, and a few far.
        const double offset = i % 10 == 0 ? random.uniform(-0.5, 1.0) : random.uniform(-3.0, 3.0) * tolerance;
        const Eigen::Vector3d centre =
            arc.pointAt(random.uniform(0.0, arc.angle)) + (r + needle + offset) * random.unit();
        auto environment = std::make_shared<ObstacleEnvironment>(
            std::vector<Sphere>{{centre, r}}, std::vector<AlignedBox>{}, std::vector<TriangleMesh>{});
        const FclArcValidator validator(environment, needle, tolerance);
        const double exact = arc.distanceTo(centre) - r - needle;
        const bool valid = validator.isArcValid(arc);
        if (exact <= 0)
        {
            EXPECT_FALSE(valid) << "missed a collision, exact clearance " << exact;
            ++collisions;
        }
        if (!valid)
        {
            EXPECT_LT(exact, tolerance + 1e-12) << "false alarm beyond the tolerance";
            alarms += exact > 0;
        }
        const double clearance = validator.clearance(arc);
        EXPECT_LE(clearance, std::max(exact, 0.0) + 1e-9);
        EXPECT_GE(clearance, exact - tolerance - 1e-9);
    }
    EXPECT_GT(collisions, 300);  // the battery does probe both sides of the boundary
    EXPECT_GT(alarms, 0);
}

TEST(FclArcValidator, BoxesAgreeWithADenseSampling)
{
    RandomGeometry random(52);
    const double tolerance = 2e-3;
    int collisions = 0;
    for (int i = 0; i < 400; ++i)
    {
        const Arc arc = random.arc(kPi);
        const Eigen::Vector3d near = arc.pointAt(random.uniform(0.0, arc.angle));
        const Eigen::Vector3d half(random.uniform(0.02, 0.3), random.uniform(0.02, 0.3), random.uniform(0.02, 0.3));
        const Eigen::Vector3d centre =
            near + random.unit().cwiseProduct(half + Eigen::Vector3d::Constant(random.uniform(-0.01, 0.01)));
        const AlignedBox box{centre - half, centre + half};
        auto environment = std::make_shared<ObstacleEnvironment>(std::vector<Sphere>{}, std::vector<AlignedBox>{box},
                                                                 std::vector<TriangleMesh>{});
        const FclArcValidator validator(environment, 0.0, tolerance);
        const auto [sampled, spacing] = sampledBoxClearance(arc, box);
        const bool valid = validator.isArcValid(arc);
        // The true clearance lies in [sampled - spacing / 2, sampled].
        if (sampled <= 0)
        {
            EXPECT_FALSE(valid) << "missed a collision";
            ++collisions;
        }
        if (!valid)
            EXPECT_LT(sampled - 0.5 * spacing, tolerance) << "false alarm beyond the tolerance";
    }
    EXPECT_GT(collisions, 50);
}

TEST(FclArcValidator, AClosedMeshIsTheSolidItBounds)
{
    const TriangleMesh cube = readMeshFile(dataPath("unit_cube.obj"));
    auto asMesh = std::make_shared<ObstacleEnvironment>(std::vector<Sphere>{}, std::vector<AlignedBox>{},
                                                        std::vector<TriangleMesh>{cube});
    auto asBox = std::make_shared<ObstacleEnvironment>(
        std::vector<Sphere>{}, std::vector<AlignedBox>{{Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()}},
        std::vector<TriangleMesh>{});
    const double tolerance = 1e-3;
    const FclArcValidator mesh(asMesh, 0.0, tolerance), box(asBox, 0.0, tolerance);
    RandomGeometry random(53);
    int blocked = 0;
    for (int i = 0; i < 400; ++i)
    {
        Arc arc = random.arc(kPi);
        arc.radius *= 0.3;
        arc.center = Eigen::Vector3d::Constant(0.5) + random.point(0.9);
        const auto [sampled, spacing] = sampledBoxClearance(arc, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()});
        if (std::abs(sampled) > tolerance + spacing)  // away from the boundary both must agree
            EXPECT_EQ(mesh.isArcValid(arc), box.isArcValid(arc)) << "sampled clearance " << sampled;
        blocked += !mesh.isArcValid(arc);
    }
    EXPECT_GT(blocked, 50);
    // An arc wholly inside touches no triangle, yet is blocked.
    Arc small;
    small.center = Eigen::Vector3d::Constant(0.5);
    small.radius = 0.1;
    small.angle = 1.0;
    EXPECT_FALSE(mesh.isArcValid(small));
    EXPECT_EQ(asMesh->distanceToCapsule(small.start(), small.end(), 0.0), 0.0);
    EXPECT_TRUE(cube.contains(Eigen::Vector3d::Constant(0.5)));
    EXPECT_FALSE(cube.contains(Eigen::Vector3d(1.5, 0.5, 0.5)));
}

TEST(FclArcValidator, ValidFractionStopsBeforeTheFirstCollision)
{
    auto environment = std::make_shared<ObstacleEnvironment>(std::vector<Sphere>{{Eigen::Vector3d(0.0, 1.0, 0.0), 0.1}},
                                                             std::vector<AlignedBox>{}, std::vector<TriangleMesh>{});
    const FclArcValidator validator(environment, 0.0, 1e-3);
    Arc arc;  // unit circle from (1, 0, 0) towards (0, 1, 0), half a turn
    arc.angle = kPi;
    const double fraction = validator.validFraction(arc);
    EXPECT_GT(fraction, 0.3);
    EXPECT_LT(fraction, 0.5);
    // The arc up to that fraction clears the sphere.
    Arc prefix = arc;
    prefix.angle = fraction * arc.angle;
    EXPECT_TRUE(validator.isArcValid(prefix));
}

TEST(MeshReader, ReadsClosedMeshesAndRefusesTheRestNamingTheFile)
{
    for (const char *name : {"unit_cube.obj", "unit_cube.stl"})
    {
        const TriangleMesh mesh = readMeshFile(dataPath(name));
        EXPECT_EQ(mesh.vertices.size(), 8u) << name;
        EXPECT_EQ(mesh.triangles.size(), 12u) << name;
        EXPECT_EQ(mesh.openEdges(), 0u);
        EXPECT_NEAR(mesh.windingNumber(Eigen::Vector3d(0.2, 0.7, 0.9)), 1.0, 1e-12);
        EXPECT_NEAR(mesh.windingNumber(Eigen::Vector3d(2.0, 0.7, 0.9)), 0.0, 1e-12);
    }
    for (const char *name : {"missing.stl", "not_a_mesh.stl", "open_cube.obj"})
    {
        try
        {
            readMeshFile(dataPath(name));
            ADD_FAILURE() << name << " was accepted";
        }
        catch (const MeshError &e)
        {
            const std::string what = e.what();
            EXPECT_NE(what.find(name), std::string::npos) << what;
            EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        }
    }
}
