// Planning around obstacles: a mesh that blocks the Example 1 optimum, the vessel example with a
// needle diameter, and every plan replayed clear of every obstacle.
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/solver/ProblemSolver.h"
#include "support/PlanChecks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

using namespace needleplan;
using testing_support::examplePath;
using testing_support::replayLibraryPlan;

namespace
{
    const std::string kOctahedron = std::string(NEEDLEPLAN_SOURCE_DIR) + "/tests/data/octahedron.obj";

    /** Example 1 in the paper's pattern (the obstacles below sit on that pattern's optimum). */
    nlohmann::json example1WithObstacles(const nlohmann::json &obstacles)
    {
        std::ifstream in(examplePath("paper_example1.json"));
        nlohmann::json problem = nlohmann::json::parse(in);
        problem.erase("reference");
        problem["search"]["tree_of_arcs"] = false;
        problem["obstacles"] = obstacles;
        return problem;
    }

    const Solution &example1()
    {
        static const Solution solution =
            solveProblem(parseProblem(example1WithObstacles(nlohmann::json::array()).dump()), 2);
        return solution;
    }

    const Solution &example1Tree()
    {
        static const Solution solution = solveProblem(readProblemFile(examplePath("paper_example1.json")), 2);
        return solution;
    }

}  // namespace

TEST(Obstacles, AMeshOnTheOptimumMovesThePlanAndTheNewPlanStaysClear)
{
    const nlohmann::json document = example1WithObstacles({{{"type", "mesh"}, {"file", kOctahedron}}});
    const Problem problem = parseProblem(document.dump());
    ASSERT_EQ(problem.meshes.size(), 1u);
    // The octahedron sits on the unobstructed optimum's first arc: that arc is now refused.
    const InsertionChain &optimum = *example1().search.best;
    EXPECT_FALSE(makeArcValidator(problem)->isArcValid(optimum.arcs[0].arc));

    const Solution solution = solveProblem(problem, 2);
    ASSERT_TRUE(solution.plan.feasible);
    EXPECT_GT(solution.plan.tissueDamage, example1().plan.tissueDamage);
    const replay::Report report = replayLibraryPlan(solution.plan, replay::worldFromProblem(document));
    EXPECT_TRUE(report.ok) << report.summary();
    EXPECT_GT(report.minClearance, 0.0);
    // The map changes around the optimum only: no port got cheaper, some got dearer.
    std::size_t dearer = 0;
    for (std::size_t p = 0; p < solution.search.maps.minimum.size(); ++p)
    {
        EXPECT_GE(solution.search.maps.minimum[p], example1().search.maps.minimum[p]);
        dearer += solution.search.maps.minimum[p] > example1().search.maps.minimum[p];
    }
    EXPECT_GT(dearer, 0u);
}

TEST(Obstacles, AMeshsOwnClearanceKeepsThePlanFartherFromIt)
{
    // The octahedron on the optimum, placed by a scale and a transform that cancel (about its
    // centre), with a clearance of its own: the plan keeps that much more from it.
    const double s = 0.5, cx = 0.3642, cy = 0.5005, cz = 0.7004;
    const nlohmann::json placed = {{"type", "mesh"}, {"file", kOctahedron}, {"scale", s},
                                   {"transform", {{2, 0, 0, 0}, {0, 2, 0, 0}, {0, 0, 2, 0}, {0, 0, 0, 1}}}};
    nlohmann::json withClearance = placed;
    withClearance["name"] = "vessel";
    withClearance["clearance"] = 0.03;
    const nlohmann::json document = example1WithObstacles(nlohmann::json::array({withClearance}));
    const Problem problem = parseProblem(document.dump());
    ASSERT_EQ(problem.meshes.size(), 1u);
    EXPECT_NEAR(problem.meshes[0].mesh.vertices[0].x(), cx + 0.06, 1e-6);  // assimp reads floats
    EXPECT_NEAR(problem.meshes[0].mesh.vertices[0].y(), cy, 1e-6);
    EXPECT_NEAR(problem.meshes[0].mesh.vertices[0].z(), cz, 1e-6);
    const Solution plain = solveProblem(parseProblem(example1WithObstacles(nlohmann::json::array({placed})).dump()), 2);
    const Solution solution = solveProblem(problem, 2);
    ASSERT_TRUE(plain.plan.feasible);
    ASSERT_TRUE(solution.plan.feasible);
    EXPECT_GT(solution.plan.tissueDamage, plain.plan.tissueDamage);
    // The replay measures the clearance beyond the mesh's own.
    const replay::Report report = replayLibraryPlan(solution.plan, replay::worldFromProblem(document));
    EXPECT_TRUE(report.ok) << report.summary();
    EXPECT_GT(report.minClearance, 0.0);
    // The plain plan passes closer than the clearance asks.
    const replay::Report close = replayLibraryPlan(plain.plan, replay::worldFromProblem(document));
    EXPECT_FALSE(close.ok) << close.summary();
}

TEST(Obstacles, ABoxOnTheOptimumMovesThePlanAndTheNewPlanStaysClear)
{
    const nlohmann::json box = example1WithObstacles(
        {{{"type", "box"}, {"min", {0.3, 0.44, 0.64}}, {"max", {0.42, 0.56, 0.76}}}});
    const Solution withBox = solveProblem(parseProblem(box.dump()), 2);
    ASSERT_TRUE(withBox.plan.feasible);
    EXPECT_GT(withBox.plan.tissueDamage, example1().plan.tissueDamage);
    const replay::Report report = replayLibraryPlan(withBox.plan, replay::worldFromProblem(box));
    EXPECT_TRUE(report.ok) << report.summary();
}

TEST(Obstacles, TheVesselExampleClearsTheVesselWithTheNeedlesDiameter)
{
    const std::string file = examplePath("vessel_blocks_example1.json");
    const Problem problem = readProblemFile(file);
    EXPECT_EQ(problem.needleDiameter, 0.02);
    const Solution solution = solveProblem(problem, 2);
    const replay::World world = replay::worldFromProblemFile(file);
    EXPECT_EQ(world.meshes.size(), 1u);
    EXPECT_EQ(world.needleRadius, 0.01);
    // Both optima move, the paper pattern's and the tree of arcs', and both new plans clear the
    // vessels; each unobstructed optimum would pierce one.
    for (const auto &[plan, unobstructed] :
         {std::pair<const Plan *, const Plan *>{&solution.patternPlan, &example1().plan},
          std::pair<const Plan *, const Plan *>{&solution.plan, &example1Tree().plan}})
    {
        ASSERT_TRUE(plan->feasible);
        EXPECT_GT(plan->tissueDamage, unobstructed->tissueDamage);
        EXPECT_NE(plan->port, unobstructed->port);
        const replay::Report report = replayLibraryPlan(*plan, world);
        EXPECT_TRUE(report.ok) << report.summary();
        EXPECT_GT(report.minClearance, 0.0);
        EXPECT_FALSE(replayLibraryPlan(*unobstructed, world).ok);
    }
}

TEST(Obstacles, TheNeedlesDiameterKeepsItFartherFromASphere)
{
    // A sphere just beside the optimum: the centre line clears it, a thick needle does not.
    const InsertionChain &optimum = *example1().search.best;
    const Eigen::Vector3d mid = optimum.arcs[0].arc.pointAt(0.5 * optimum.arcs[0].arc.angle);
    const Eigen::Vector3d side = optimum.arcs[0].arc.normal();
    const Eigen::Vector3d centre = mid + 0.06 * side;
    nlohmann::json document = example1WithObstacles(
        {{{"type", "sphere"}, {"center", {centre.x(), centre.y(), centre.z()}}, {"radius", 0.05}}});
    const Solution thin = solveProblem(parseProblem(document.dump()), 2);
    EXPECT_EQ(planToJson(thin.plan), planToJson(example1().plan));
    document["needle"]["diameter"] = 0.04;
    const Solution thick = solveProblem(parseProblem(document.dump()), 2);
    ASSERT_TRUE(thick.plan.feasible);
    EXPECT_GT(thick.plan.tissueDamage, example1().plan.tissueDamage);
    const replay::Report report = replayLibraryPlan(thick.plan, replay::worldFromProblem(document));
    EXPECT_TRUE(report.ok) << report.summary();
}
