// Mesh obstacles as they come (docs/format.md, "obstacles"): a selection of a file's meshes or
// nodes, scaled and transformed, solid or shell, and every obstacle's name and clearance, from
// the reader through validation to the validity checks and back out through the writer.
#include "needleplan/plan/MeshReader.h"
#include "needleplan/plan/ObstacleAt.h"
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/plan/ProblemValidation.h"
#include "needleplan/plan/ProblemWriter.h"
#include "needleplan/validity/ObstacleEnvironment.h"
#include "needleplan/validity/ProblemArcValidator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <random>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <thread>
#include <utility>
#include <vector>

using namespace needleplan;

namespace
{
    const std::string kData = std::string(NEEDLEPLAN_SOURCE_DIR) + "/tests/data";
    const std::string kAtlas = NEEDLEPLAN_ATLAS_DIR;  // tests/CMakeLists.txt

    /** A problem around the given obstacles: a needle of radius 1 and diameter 0.02, one target
        far from them, the skin at z = -1 (above every test mesh). */
    std::string problemText(const std::string &obstacles, const std::string &target = "[5, 5, 3]")
    {
        return R"({"needle": {"radius": 1, "diameter": 0.02}, "targets": [)" + target +
               R"(], "ports": {"x": [4, 6], "y": [4, 6], "z": -1, "grid": [3, 3]},
                  "search": {"rotation_samples": 8}, "obstacles": [)" + obstacles + "]}";
    }

    Problem read(const std::string &obstacles, const std::string &target = "[5, 5, 3]")
    {
        return parseProblem(problemText(obstacles, target), "p.json", kData);
    }

    /** The reader's message for \e obstacles, or "no error". */
    std::string message(const std::string &obstacles, const std::string &target = "[5, 5, 3]")
    {
        try
        {
            read(obstacles, target);
        }
        catch (const ProblemError &e)
        {
            return e.what();
        }
        return "no error";
    }

    /** validateProblem's message, or "no error". */
    std::string validationMessage(const Problem &p)
    {
        try
        {
            validateProblem(p);
        }
        catch (const ProblemError &e)
        {
            return e.what();
        }
        return "no error";
    }

    /** An arc in the plane z = 0.5 that passes the unit cube (and the sphere of radius 0.5 at
        its centre) at a distance of exactly 0.3, nearest at (0.5, -0.3, 0.5). */
    Arc arcPassingTheCube()
    {
        Arc arc;
        arc.center = Eigen::Vector3d(0.5, -2.0, 0.5);
        arc.radius = 1.7;
        arc.e1 = Eigen::Vector3d(-std::sin(0.3), std::cos(0.3), 0.0);
        arc.e2 = Eigen::Vector3d(std::cos(0.3), std::sin(0.3), 0.0);
        arc.angle = 0.6;
        return arc;
    }

    /** An arc wholly inside the unit cube. */
    Arc arcInsideTheCube()
    {
        Arc arc;
        arc.center = Eigen::Vector3d::Constant(0.5);
        arc.radius = 0.2;
        arc.angle = 1.0;
        return arc;
    }

    bool valid(const Problem &p, const Arc &arc)
    {
        return makeArcValidator(p)->isArcValid(arc);
    }

    std::string file(const std::string &name)
    {
        return (std::filesystem::path(kData) / name).string();
    }
}  // namespace

TEST(MeshObstacle, SelectsNamedMeshesOfAnObj)
{
    const Problem right = read(R"({"type": "mesh", "file": "two_cubes.obj", "meshes": ["right"]})");
    ASSERT_EQ(right.meshes.size(), 1u);
    EXPECT_EQ(right.meshes[0].mesh.triangles.size(), 12u);
    EXPECT_EQ(right.meshes[0].mesh.bounds().min, Eigen::Vector3d(2, 0, 0));
    EXPECT_EQ(right.meshes[0].meshes, std::vector<std::string>({"right"}));
    const Problem all = read(R"({"type": "mesh", "file": "two_cubes.obj"})");
    EXPECT_EQ(all.meshes[0].mesh.triangles.size(), 24u);
    EXPECT_EQ(all.meshes[0].mesh.bounds().max, Eigen::Vector3d(3, 1, 1));
}

TEST(MeshObstacle, SelectsGltfNodesWithTheirTransformsAndMeshesByTheirNames)
{
    // "zone_R" is translated by x 2 in the file; "gland" holds both zones.
    const TriangleMesh zoneR = readMeshFile(file("two_zones.gltf"), {{"zone_R"}});
    EXPECT_EQ(zoneR.bounds().min, Eigen::Vector3d(2, 0, 0));
    EXPECT_EQ(zoneR.triangles.size(), 12u);
    const TriangleMesh byMesh = readMeshFile(file("two_zones.gltf"), {{"zone_R_mesh"}});
    EXPECT_EQ(byMesh.vertices, zoneR.vertices);
    const TriangleMesh zoneL = readMeshFile(file("two_zones.gltf"), {{"zone_L"}});
    EXPECT_EQ(zoneL.bounds().max, Eigen::Vector3d(1, 1, 1));
    const TriangleMesh gland = readMeshFile(file("two_zones.gltf"), {{"gland"}});
    EXPECT_EQ(gland.triangles.size(), 24u);
    EXPECT_EQ(gland.bounds().max, Eigen::Vector3d(3, 1, 1));
    // A node and a mesh under it are taken once.
    EXPECT_EQ(readMeshFile(file("two_zones.gltf"), {{"gland", "zone_R"}}).triangles.size(), 24u);
}

TEST(MeshObstacle, ReadsPly)
{
    const TriangleMesh cube = readMeshFile(file("unit_cube.ply"));
    EXPECT_EQ(cube.triangles.size(), 12u);
    EXPECT_EQ(cube.vertices.size(), 8u);
    EXPECT_EQ(cube.openEdges(), 0u);
    EXPECT_TRUE(cube.contains(Eigen::Vector3d::Constant(0.5)));
}

TEST(MeshObstacle, AnUnknownNameListsTheFilesNames)
{
    EXPECT_EQ(message(R"({"type": "mesh", "file": "two_cubes.obj", "meshes": ["left", "middle"]})"),
              "p.json: field 'obstacles[0].meshes[1]': mesh file '" + file("two_cubes.obj") +
                  "': has no mesh or node named 'middle' (it has 'two_cubes.obj', 'left', 'right')");
    EXPECT_EQ(message(R"({"type": "mesh", "file": "two_zones.gltf", "meshes": ["zone_X"]})"),
              "p.json: field 'obstacles[0].meshes[0]': mesh file '" + file("two_zones.gltf") +
                  "': has no mesh or node named 'zone_X' (it has 'gland', 'zone_L', 'meshes[0]', 'zone_R', "
                  "'zone_R_mesh')");
}

TEST(MeshObstacle, AModelFileSlicerTaggedLpsLiesWhereSlicerShowsIt)
{
    // 3D Slicer saves models in LPS and says so in the file (SPACE=LPS): in a problem in RAS
    // (the default) the cube [0, 1]^3 of the file is [-1, 0] x [-1, 0] x [0, 1].
    const auto dir = std::filesystem::temp_directory_path() / "needleplan_mesh_space";
    std::filesystem::create_directories(dir);
    std::ifstream cube(kData + "/unit_cube.obj");
    const std::string tagged = (dir / "cube_lps.obj").string();
    std::ofstream(tagged) << "# 3D Slicer output. SPACE=LPS\n" << cube.rdbuf();
    const std::string obstacle = R"({"type": "mesh", "file": ")" + tagged + "\"}";
    EXPECT_EQ(message(obstacle, "[-0.5, -0.5, 0.5]"),
              "p.json: field 'targets[0] (-0.5, -0.5, 0.5)': lies inside obstacles[0]");
    EXPECT_EQ(message(obstacle, "[0.5, 0.5, 0.5]"), "no error");
    EXPECT_EQ(read(obstacle).meshes[0].mesh.bounds().min, Eigen::Vector3d(-1, -1, 0));
    // In a problem in LPS its coordinates are the file's.
    const Problem lps = parseProblem("{\"frame\": \"LPS\", " + problemText(obstacle).substr(1), "p.json", kData);
    EXPECT_EQ(lps.meshes[0].mesh.bounds().min, Eigen::Vector3d(0, 0, 0));
    std::filesystem::remove_all(dir);
}

TEST(MeshObstacle, ScaleThenTransformPlaceTheMesh)
{
    // p = T (s p_file): the cube scaled by 2 ([0, 2]^3), then moved by (10, 0, 0).
    const std::string placed = R"({"type": "mesh", "file": "unit_cube.obj", "scale": 2,
        "transform": [[1, 0, 0, 10], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]})";
    const Problem p = read(placed);
    EXPECT_EQ(p.meshes[0].mesh.bounds().min, Eigen::Vector3d(10, 0, 0));
    EXPECT_EQ(p.meshes[0].mesh.bounds().max, Eigen::Vector3d(12, 2, 2));
    // A target at (11.5, 1.5, 1.5) is blocked only by the placed cube.
    EXPECT_EQ(message(R"({"type": "mesh", "file": "unit_cube.obj"})", "[11.5, 1.5, 1.5]"), "no error");
    EXPECT_EQ(message(R"({"type": "mesh", "file": "unit_cube.obj", "scale": 2})", "[11.5, 1.5, 1.5]"), "no error");
    EXPECT_EQ(message(placed, "[11.5, 1.5, 1.5]"),
              "p.json: field 'targets[0] (11.5, 1.5, 1.5)': lies inside obstacles[0]");
    // A rotation of a quarter turn about z: x -> y.
    const Problem turned = read(R"({"type": "mesh", "file": "two_cubes.obj", "meshes": ["right"],
        "transform": [[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]})");
    EXPECT_EQ(turned.meshes[0].mesh.bounds().min, Eigen::Vector3d(-1, 2, 0));
}

TEST(MeshObstacle, AShellBlocksOnlyItsTriangles)
{
    const Arc inside = arcInsideTheCube();
    // The open cube as a shell: a path wholly inside is valid, one crossing a wall is not.
    const Problem shell = read(R"({"type": "mesh", "file": "open_cube.obj", "surface": "shell"})");
    EXPECT_EQ(shell.meshes[0].surface, MeshSurface::Shell);
    EXPECT_TRUE(valid(shell, inside));
    Arc crossing = inside;
    crossing.radius = 0.7;
    EXPECT_FALSE(valid(shell, crossing));
    // The closed cube as a solid (the default) blocks its inside; as a shell it does not.
    EXPECT_FALSE(valid(read(R"({"type": "mesh", "file": "unit_cube.obj"})"), inside));
    EXPECT_TRUE(valid(read(R"({"type": "mesh", "file": "unit_cube.obj", "surface": "shell"})"), inside));
    // A target inside a shell is fine, one inside the solid is not.
    EXPECT_EQ(message(R"({"type": "mesh", "file": "open_cube.obj", "surface": "shell"})", "[0.5, 0.5, 0.5]"),
              "no error");
    EXPECT_EQ(message(R"({"type": "mesh", "file": "unit_cube.obj", "name": "prostate"})", "[0.5, 0.5, 0.5]"),
              "p.json: field 'targets[0] (0.5, 0.5, 0.5)': lies inside obstacles[0] \"prostate\"");
}

TEST(MeshObstacle, TheEnvironmentSkipsTheInsideOfShells)
{
    const TriangleMesh cube = readMeshFile(file("unit_cube.obj"));
    const ObstacleEnvironment solid({}, {}, {cube});
    const ObstacleEnvironment shell({}, {}, {cube}, {MeshSurface::Shell});
    const Eigen::Vector3d centre = Eigen::Vector3d::Constant(0.5);
    EXPECT_TRUE(solid.contains(centre));
    EXPECT_FALSE(shell.contains(centre));
    EXPECT_EQ(solid.distanceToCapsule(centre, centre, 0.1), 0.0);
    EXPECT_NEAR(shell.distanceToCapsule(centre, centre, 0.1), 0.4, 1e-9);
    EXPECT_TRUE(shell.collidesWithCapsule(centre, Eigen::Vector3d(0.5, 0.5, 1.5), 0.01));
}

TEST(MeshObstacle, DistancesFromSeveralThreadsAtOnceAreTheOnesFromOne)
{
    // The distance queries' trees are built on the first one, from whichever thread asks.
    const TriangleMesh cube = readMeshFile(file("unit_cube.obj"));
    const auto environment = [&cube] {
        return std::make_unique<ObstacleEnvironment>(std::vector<Sphere>{{Eigen::Vector3d(3, 0.5, 0.5), 0.5}},
                                                     std::vector<AlignedBox>{}, std::vector<TriangleMesh>{cube});
    };
    std::vector<Eigen::Vector3d> points;
    for (int k = 0; k < 64; ++k)
        points.emplace_back(-1.0 + 0.08 * k, 0.5, 0.2 + 0.01 * k);
    const Eigen::Vector3d offset(0.0, 0.3, 0.0);
    const auto distances = [&points, &offset](const ObstacleEnvironment &obstacles) {
        std::vector<double> result;
        for (const Eigen::Vector3d &p : points)
            result.push_back(obstacles.distanceToCapsule(p, p + offset, 0.05));
        return result;
    };
    const std::vector<double> expected = distances(*environment());
    EXPECT_EQ(std::count(expected.begin(), expected.end(), 0.0), 27);  // touching, inside, or clear
    const auto shared = environment();
    EXPECT_TRUE(shared->collidesWithCapsule(points[12], points[12] + offset, 0.05));  // collisions come first
    std::vector<double> first, second;
    std::thread other([&] { second = distances(*shared); });
    first = distances(*shared);
    other.join();
    EXPECT_EQ(first, expected);
    EXPECT_EQ(second, expected);
}

namespace
{
    /** Points about \e mesh: spread over its bounding box and beyond, and close to its surface
        (about vertices and off face centres, 1e-3 to 1e-12 of its size away). */
    std::vector<Eigen::Vector3d> pointsAbout(const TriangleMesh &mesh, unsigned seed)
    {
        std::mt19937 rng(seed);
        const AlignedBox box = mesh.bounds();
        const Eigen::Vector3d size = box.max - box.min;
        std::uniform_real_distribution<double> unit(0.0, 1.0), signedUnit(-1.0, 1.0);
        std::vector<Eigen::Vector3d> points;
        for (int k = 0; k < 1500; ++k)
            points.push_back(box.min - 0.1 * size +
                             (1.2 * size).cwiseProduct(Eigen::Vector3d(unit(rng), unit(rng), unit(rng))));
        for (std::size_t k = 0; k < 300; ++k)
        {
            const Eigen::Vector3i &t = mesh.triangles[std::size_t(rng()) % mesh.triangles.size()];
            const Eigen::Vector3d a = mesh.vertices[std::size_t(t[0])], b = mesh.vertices[std::size_t(t[1])],
                                  c = mesh.vertices[std::size_t(t[2])];
            const Eigen::Vector3d normal = (b - a).cross(c - a).normalized();
            const Eigen::Vector3d random =
                Eigen::Vector3d(signedUnit(rng), signedUnit(rng), signedUnit(rng)).normalized();
            for (double away : {1e-3, 1e-6, 1e-9, 1e-12})
            {
                const double d = away * size.maxCoeff();
                points.push_back((a + b + c) / 3.0 + d * normal);
                points.push_back((a + b + c) / 3.0 - d * normal);
                points.push_back(a + d * random);
            }
        }
        return points;
    }

    /** How many of \e points the environment of \e mesh alone finds inside other than
        TriangleMesh::contains() does, asked twice (the second time from the cells it kept). */
    std::size_t insideDisagreements(const TriangleMesh &mesh, const std::vector<Eigen::Vector3d> &points,
                                    std::size_t &inside)
    {
        const ObstacleEnvironment environment({}, {}, {mesh});
        std::size_t disagreements = 0;
        inside = 0;
        for (int pass = 0; pass < 2; ++pass)
            for (const Eigen::Vector3d &p : points)
            {
                const bool expected = mesh.contains(p);
                inside += expected && pass == 0 ? 1 : 0;
                disagreements += environment.contains(p) != expected ? 1 : 0;
            }
        return disagreements;
    }
}  // namespace

TEST(MeshObstacle, TheEnvironmentFindsTheInsideTheWindingNumberFinds)
{
    // The environment keeps the inside of each cell of a grid that the surface does not reach.
    std::vector<TriangleMesh> meshes = {readMeshFile(file("octahedron.obj")), readMeshFile(file("two_cubes.obj"))};
    const std::string prostate = kAtlas + "/VH_M_Prostate.glb";
    if (std::filesystem::exists(prostate))  // concave, 5 990 triangles, in millimetres
        meshes.push_back(readMeshFile(
            prostate, {{"VH_M_peripheral_zone_of_prostate_L", "VH_M_peripheral_zone_of_prostate_R"}, 1000.0}));
    for (std::size_t m = 0; m < meshes.size(); ++m)
    {
        const std::vector<Eigen::Vector3d> points = pointsAbout(meshes[m], unsigned(m + 1));
        std::size_t inside = 0;
        EXPECT_EQ(insideDisagreements(meshes[m], points, inside), 0u) << "mesh " << m;
        EXPECT_GT(inside, points.size() / 10) << "mesh " << m;
        EXPECT_LT(inside, points.size() * 9 / 10) << "mesh " << m;
    }
}

TEST(MeshObstacle, ItsClearanceKeepsTheNeedleFartherFromThatObstacleOnly)
{
    // The arc passes each obstacle at 0.3; the needle's radius is 0.01, the tolerance 1e-3.
    const Arc arc = arcPassingTheCube();
    for (const std::string shape : {R"("type": "mesh", "file": "unit_cube.obj")",
                                    R"("type": "box", "min": [0, 0, 0], "max": [1, 1, 1])",
                                    R"("type": "sphere", "center": [0.5, 0.5, 0.5], "radius": 0.5)"})
    {
        EXPECT_TRUE(valid(read("{" + shape + "}"), arc)) << shape;
        EXPECT_TRUE(valid(read("{" + shape + R"(, "clearance": 0.28})"), arc)) << shape;
        EXPECT_FALSE(valid(read("{" + shape + R"(, "clearance": 0.3})"), arc)) << shape;
        // Beside a far obstacle with a larger clearance (another FCL group), and with
        // limits.min_clearance added on top.
        const std::string far = R"({"type": "box", "min": [20, 20, 20], "max": [21, 21, 21], "clearance": 1})";
        EXPECT_TRUE(valid(read("{" + shape + R"(, "clearance": 0.28}, )" + far), arc)) << shape;
        EXPECT_FALSE(valid(read("{" + shape + R"(, "clearance": 0.3}, )" + far), arc)) << shape;
        Problem limited = read("{" + shape + R"(, "clearance": 0.2})");
        EXPECT_TRUE(valid(limited, arc)) << shape;
        limited.limits.minClearance = 0.1;
        EXPECT_FALSE(valid(limited, arc)) << shape;
    }
    // The clearance of one obstacle does not reach another: a far box with a clearance of 1,
    // the cube without.
    EXPECT_TRUE(valid(read(R"({"type": "mesh", "file": "unit_cube.obj"},
        {"type": "mesh", "file": "unit_cube.obj", "transform": [[1, 0, 0, 20], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
         "clearance": 1})"),
                      arc));
}

TEST(MeshObstacle, ATargetWithinAnObstaclesClearanceIsAnError)
{
    // (0.5, -0.5, 0.5) is 0.5 from the cube and the ball.
    const std::string target = "[0.5, -0.5, 0.5]";
    EXPECT_EQ(message(R"({"type": "mesh", "file": "unit_cube.obj", "clearance": 0.4})", target), "no error");
    EXPECT_EQ(
        message(R"({"type": "mesh", "file": "unit_cube.obj", "name": "urethra", "clearance": 0.6})", target),
        "p.json: field 'targets[0] (0.5, -0.5, 0.5)': lies within 0.6 of obstacles[0] \"urethra\" (its clearance)");
    EXPECT_EQ(message(R"({"type": "box", "min": [0, 0, 0], "max": [1, 1, 1], "clearance": 0.6})", target),
              "p.json: field 'targets[0] (0.5, -0.5, 0.5)': lies within 0.6 of obstacles[0] (its clearance)");
    EXPECT_EQ(
        message(R"({"type": "sphere", "center": [0.5, 0.5, 0.5], "radius": 0.5},
                         {"type": "sphere", "center": [0.5, 0.5, 0.5], "radius": 0.5, "name": "vessel", "clearance": 0.6})",
                target),
        "p.json: field 'targets[0] (0.5, -0.5, 0.5)': lies within 0.6 of obstacles[1] \"vessel\" (its clearance)");
    EXPECT_EQ(message(R"({"type": "mesh", "file": "open_cube.obj", "surface": "shell", "clearance": 0.6})", target),
              "p.json: field 'targets[0] (0.5, -0.5, 0.5)': lies within 0.6 of obstacles[0] (its clearance)");
}

TEST(MeshObstacle, ATargetOnAShellsTriangleLiesOnItThoughRoundOffPutsItBeside)
{
    // (0.3, 0.65, 1.5) lies in the triangle (0.2, 0.5, 1.5), (0.4, 0.5, 1.5), (0.3, 0.9, 1.5); its
    // computed distance is 5.6e-17, not 0, and the needle touching the shell there is refused.
    EXPECT_EQ(message(R"({"type": "mesh", "file": "one_triangle_shell.obj", "surface": "shell"})", "[0.3, 0.65, 1.5]"),
              "p.json: field 'targets[0] (0.3, 0.65, 1.5)': lies on obstacles[0]");
    EXPECT_EQ(message(R"({"type": "mesh", "file": "one_triangle_shell.obj", "surface": "shell"})", "[0.3, 0.65, 1.51]"),
              "no error");
}

TEST(MeshObstacle, BadInputsNameTheField)
{
    const std::string cube = R"("type": "mesh", "file": "unit_cube.obj")";
    EXPECT_EQ(message("{" + cube + R"(, "scale": 0})"), "p.json: field 'obstacles[0].scale': must be > 0, not 0");
    EXPECT_EQ(message("{" + cube + R"(, "scale": -2})"), "p.json: field 'obstacles[0].scale': must be > 0, not -2");
    EXPECT_EQ(message("{" + cube + R"(, "transform": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]})"),
              "p.json: field 'obstacles[0].transform': must have 4 entries, not 3");
    EXPECT_EQ(message("{" + cube + R"(, "transform": [[1, 0, 0, 0], [0, 1, 0], [0, 0, 1, 0], [0, 0, 0, 1]]})"),
              "p.json: field 'obstacles[0].transform[1]': must have 4 entries, not 3");
    EXPECT_EQ(message("{" + cube + R"(, "transform": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]})"),
              "p.json: field 'obstacles[0].transform[3]': must be [0, 0, 0, 1] (an affine transform)");
    EXPECT_EQ(message("{" + cube + R"(, "transform": [[1, 0, 0, 0], [2, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]})"),
              "p.json: field 'obstacles[0].transform': must be invertible (its 3x3 part is singular)");
    EXPECT_EQ(message("{" + cube + R"(, "transform": [[1, 0, 0, 0], [0, "x", 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]})"),
              "p.json: field 'obstacles[0].transform[1][1]': must be a number");
    EXPECT_EQ(message("{" + cube + R"(, "surface": "hollow"})"),
              "p.json: field 'obstacles[0].surface': must be \"solid\" or \"shell\", not \"hollow\"");
    EXPECT_EQ(message("{" + cube + R"(, "clearance": -1})"),
              "p.json: field 'obstacles[0].clearance': must be >= 0, not -1");
    EXPECT_EQ(message(R"({"type": "sphere", "center": [9, 9, 9], "radius": 1, "clearance": -0.5})"),
              "p.json: field 'obstacles[0].clearance': must be >= 0, not -0.5");
    EXPECT_EQ(message(R"({"type": "box", "min": [9, 9, 9], "max": [10, 10, 10], "name": ""})"),
              "p.json: field 'obstacles[0].name': must not be empty");
    EXPECT_EQ(message("{" + cube + R"(, "meshes": []})"),
              "p.json: field 'obstacles[0].meshes': must have 1 to 100000 entries, not 0");
    EXPECT_EQ(
        message(R"({"type": "mesh", "file": "open_cube.obj"})"),
        "p.json: field 'obstacles[0].file': mesh file '" + file("open_cube.obj") +
            "': is not a closed surface (4 edges not shared by exactly two triangles); use \"surface\": \"shell\"");
    EXPECT_EQ(message(R"({"type": "mesh", "file": "open_cube.obj", "surface": "solid"})"),
              message(R"({"type": "mesh", "file": "open_cube.obj"})"));
    EXPECT_EQ(message(R"({"type": "mesh", "file": "no_triangles.gltf"})"),
              "p.json: field 'obstacles[0].file': mesh file '" + file("no_triangles.gltf") + "': has no triangles");
    const std::string unreadable = message(R"({"type": "mesh", "file": "not_a_mesh.stl"})");
    EXPECT_EQ(unreadable.rfind("p.json: field 'obstacles[0].file': mesh file '" + file("not_a_mesh.stl") +
                                   "': cannot be read",
                               0),
              0u)
        << unreadable;
    EXPECT_EQ(message(R"({"type": "sphere", "center": [9, 9, 9], "radius": 1, "surface": "shell"})"),
              "p.json: unknown field 'obstacles[0].surface'");
}

TEST(MeshObstacle, BrokenFilesAreOneLineErrorsAsShellsAndSolids)
{
    // assimp crashes on the first two, never returns on the third and fourth ("PLY"), reads the
    // seventh's two billion vertices from a file of 300 bytes for minutes and gigabytes, and its
    // post-processing drops the NaN vertex of the fifth and invents a vertex for the sixth's
    // index: the reader checks the file's own data first.
    const std::vector<std::pair<std::string, std::string>> broken = {
        {"broken_truncated_binary.ply", "cannot be read: "},
        {"broken_truncated_ascii.ply", "cannot be read: a face without vertices"},
        {"broken_header_only.ply", "cannot be read: a PLY header without end_header"},
        {"broken_header_upper_case.ply", "cannot be read: a PLY header without end_header"},
        {"broken_nan_vertex.obj", "has a non-finite vertex"},
        {"broken_index_out_of_range.ply", "cannot be read: "},
        {"broken_huge_element_count.ply", "cannot be read: its PLY header declares 2000000012 elements, more than "
                                          "the 192 bytes after it can hold"},
    };
    for (const auto &[name, why] : broken)
        for (const std::string surface : {"solid", "shell"})
        {
            const std::string got =
                message(R"({"type": "mesh", "file": ")" + name + R"(", "surface": ")" + surface + R"("})");
            const std::string expected = "p.json: field 'obstacles[0].file': mesh file '" + file(name) + "': " + why;
            EXPECT_EQ(got.rfind(expected, 0), 0u) << got;
            EXPECT_EQ(got.find('\n'), std::string::npos) << got;
        }
}

TEST(MeshObstacle, ValidationChecksProblemsBuiltInCode)
{
    Problem p = read(R"({"type": "mesh", "file": "unit_cube.obj"})");
    p.meshes[0].transform(1, 2) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(validationMessage(p), "field 'meshes[0].transform[1][2]': must be a finite number");
    p.meshes[0].transform(1, 2) = 0.0;
    p.meshes[0].scale = -1.0;
    EXPECT_EQ(validationMessage(p), "field 'meshes[0].scale': must be > 0, not -1");
    p.meshes[0].scale = 1.0;
    p.meshes[0].traits.clearance = -1.0;
    EXPECT_EQ(validationMessage(p), "field 'meshes[0].clearance': must be >= 0, not -1");
    p.meshes[0].traits.clearance = 0.0;
    p.meshes[0].mesh = readMeshFile(file("open_cube.obj"), {{}, 1.0, Eigen::Matrix4d::Identity(), MeshSurface::Shell});
    EXPECT_EQ(validationMessage(p), "field 'meshes[0]': is not a closed surface (4 edges not shared by exactly two "
                                    "triangles); use \"surface\": \"shell\"");
    p.meshes[0].surface = MeshSurface::Shell;
    EXPECT_EQ(validationMessage(p), "no error");
    p.sphereTraits.push_back({"a\nb", 0.0});  // past the end of the spheres: ignored
    p.spheres.push_back({Eigen::Vector3d(5, 5, 3), 0.5});
    EXPECT_EQ(validationMessage(p), "field 'targets[0] (5, 5, 3)': lies inside spheres[0] \"a\\nb\"");
}

TEST(MeshObstacle, TheReasonNamesTheObstacle)
{
    Problem p = read(R"({"type": "box", "min": [3, 3, -2], "max": [7, 7, 0], "name": "bone"},
        {"type": "mesh", "file": "unit_cube.obj", "name": "urethra", "clearance": 0.5},
        {"type": "sphere", "center": [20, 20, 1], "radius": 1})");
    EXPECT_EQ(obstacleAt(p, Eigen::Vector3d(5, 5, -1)), "the box obstacle \"bone\"");
    EXPECT_EQ(obstacleAt(p, Eigen::Vector3d(0.5, -0.45, 0.5)),
              "the mesh obstacle \"urethra\" (" + file("unit_cube.obj") + ")");
    EXPECT_EQ(obstacleAt(p, Eigen::Vector3d(0.5, -0.55, 0.5)), "");
    EXPECT_EQ(obstacleAt(p, Eigen::Vector3d(20, 20, 1)), "a sphere obstacle");
}

TEST(MeshObstacle, TheWriterWritesTheNewFieldsBack)
{
    const Problem p = read(R"({"type": "sphere", "center": [9, 9, 9], "radius": 1, "name": "vessel"},
        {"type": "box", "min": [9, 0, 9], "max": [10, 1, 10], "clearance": 0.25},
        {"type": "mesh", "file": "two_cubes.obj", "meshes": ["right", "left"], "scale": 0.1,
         "transform": [[0, -1, 0, 0.125], [1, 0, 0, 0.3], [0, 0, 2, 1e-3], [0, 0, 0, 1]], "surface": "shell",
         "name": "urethra", "clearance": 0.5},
        {"type": "mesh", "file": "unit_cube.obj"})");
    const std::string text = problemToJson(p, kData);
    const Problem back = parseProblem(text, "back.json", kData);
    EXPECT_EQ(problemToJson(back, kData), text);
    ASSERT_EQ(back.meshes.size(), 2u);
    const MeshObstacle &m = back.meshes[0];
    EXPECT_EQ(m.file, file("two_cubes.obj"));
    EXPECT_EQ(m.meshes, std::vector<std::string>({"right", "left"}));
    EXPECT_EQ(m.scale, 0.1);
    EXPECT_EQ(m.transform, p.meshes[0].transform);
    EXPECT_EQ(m.surface, MeshSurface::Shell);
    EXPECT_EQ(m.traits.name, "urethra");
    EXPECT_EQ(m.traits.clearance, 0.5);
    EXPECT_EQ(m.mesh.vertices, p.meshes[0].mesh.vertices);
    EXPECT_EQ(back.meshes[1].surface, MeshSurface::Solid);
    EXPECT_TRUE(back.meshes[1].traits.name.empty());
    ASSERT_EQ(back.sphereTraits.size(), 1u);
    EXPECT_EQ(back.sphereTraits[0].name, "vessel");
    ASSERT_EQ(back.boxTraits.size(), 1u);
    EXPECT_EQ(back.boxTraits[0].clearance, 0.25);
    // Defaults are left out.
    EXPECT_EQ(text.find("\"scale\": 1"), std::string::npos);
    EXPECT_EQ(text.find("solid"), std::string::npos);
}

TEST(MeshObstacle, ProblemsWithoutNamesOrClearancesHaveNoTraits)
{
    const Problem p = read(R"({"type": "sphere", "center": [9, 9, 9], "radius": 1},
        {"type": "box", "min": [9, 0, 9], "max": [10, 1, 10]})");
    EXPECT_TRUE(p.sphereTraits.empty());
    EXPECT_TRUE(p.boxTraits.empty());
}

TEST(MeshObstacle, DistanceToAMesh)
{
    const TriangleMesh cube = readMeshFile(file("unit_cube.obj"));
    EXPECT_DOUBLE_EQ(cube.distanceTo(Eigen::Vector3d(2, 0.5, 0.5)), 1.0);
    EXPECT_DOUBLE_EQ(cube.distanceTo(Eigen::Vector3d(0.5, 0.5, 0.25)), 0.25);
    EXPECT_DOUBLE_EQ(cube.distanceTo(Eigen::Vector3d(2, 2, 1)), std::sqrt(2.0));
    EXPECT_DOUBLE_EQ(cube.distanceTo(Eigen::Vector3d(2, 3, 3)), 3.0);
    EXPECT_EQ(TriangleMesh{}.distanceTo(Eigen::Vector3d::Zero()), std::numeric_limits<double>::infinity());
}

TEST(MeshObstacle, TheHraProstatesPeripheralZonesAndTheUrethra)
{
    const std::string prostate = kAtlas + "/VH_M_Prostate.glb", urethra = kAtlas + "/VH_M_Urethra.glb";
    if (!std::filesystem::exists(prostate) || !std::filesystem::exists(urethra))
        GTEST_SKIP() << "the HRA atlas files are not in " << kAtlas;
    // The whole file (224676 triangles, not all closed) must read quickly: n log n.
    const auto start = std::chrono::steady_clock::now();
    const TriangleMesh whole = readMeshFile(prostate, {{}, 1.0, Eigen::Matrix4d::Identity(), MeshSurface::Shell});
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(whole.triangles.size(), 224676u);
    EXPECT_LT(seconds, 20.0);

    const std::string obstacles = R"({"type": "mesh", "file": ")" + prostate + R"(",
          "meshes": ["VH_M_peripheral_zone_of_prostate_L", "VH_M_peripheral_zone_of_prostate_R"], "scale": 1000,
          "name": "peripheral zones"},
        {"type": "mesh", "file": ")" + urethra + R"(", "scale": 1000, "surface": "shell", "name": "urethra",
          "clearance": 2})";
    const Problem p = read(obstacles, "[0, 0, 5000]");
    ASSERT_EQ(p.meshes.size(), 2u);
    const TriangleMesh &zones = p.meshes[0].mesh;
    EXPECT_EQ(zones.triangles.size(), 3012u + 2978u);
    EXPECT_EQ(zones.openEdges(), 0u);  // solid: closed
    // In millimetres: a prostate is a few centimetres across.
    const Eigen::Vector3d size = zones.bounds().max - zones.bounds().min;
    EXPECT_GT(size.maxCoeff(), 10.0);
    EXPECT_LT(size.maxCoeff(), 100.0);
    const Eigen::Vector3d zonesCentre = 0.5 * (zones.bounds().min + zones.bounds().max);
    EXPECT_EQ(p.meshes[1].surface, MeshSurface::Shell);
    EXPECT_EQ(p.meshes[1].mesh.triangles.size(), 1655u + 3309u);
    // Scale 1 leaves it in metres.
    const TriangleMesh metres = readMeshFile(prostate, {{"VH_M_peripheral_zone_of_prostate"}});
    EXPECT_NEAR((0.5 * (metres.bounds().min + metres.bounds().max) * 1000.0 - zonesCentre).norm(), 0.0, 1e-6);
    // A target inside a zone is refused, naming it.
    Eigen::Vector3d inside = zones.vertices[0];
    for (const Eigen::Vector3d &v : zones.vertices)  // find a point inside: step in from a vertex
        if (zones.contains(0.99 * v + 0.01 * zonesCentre))
        {
            inside = 0.99 * v + 0.01 * zonesCentre;
            break;
        }
    ASSERT_TRUE(zones.contains(inside));
    Problem q = p;
    q.targets = {inside};
    q.ports.z = inside.z() - 100.0;
    EXPECT_NE(validationMessage(q).find("lies inside meshes[0] \"peripheral zones\""), std::string::npos)
        << validationMessage(q);
}
