// Intermediate turns (the paper's section 5.3): a target reached by two or more arcs joined by
// spins where they end. A ring of spheres blocks every single arc from a small port region but
// leaves its middle open: no plan without intermediate turns, an S-shaped plan with one. Allowing
// more turns never costs damage, branch and bound agrees with brute force with them, and with
// none every earlier result stands. Every plan replays independently.
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/plan/ProblemWriter.h"
#include "needleplan/plan/RandomProblem.h"
#include "needleplan/solver/ProblemSolver.h"
#include "support/PlanChecks.h"
#include "support/SeededProblems.h"

#include <gtest/gtest.h>

using namespace needleplan;
using testing_support::examplePath;

namespace
{
    int insertsWithoutTarget(const Plan &plan)
    {
        int count = 0;
        for (const PlanStep &step : plan.steps)
            count += step.action == PlanStep::Action::Insert && step.reachesTarget == 0 ? 1 : 0;
        return count;
    }

    Problem tinyProblem(std::size_t targets, std::size_t spheres, std::uint64_t seed)
    {
        RandomProblemSpec spec = testing_support::seededSpec(seed, targets, spheres, 3, 12);
        spec.sphereRadiusMin = 0.05;
        spec.sphereRadiusMax = 0.12;
        Problem problem = parseProblem(problemToJson(randomProblem(spec)), "random problem");
        problem.intermediateGrid = 3;
        problem.intermediateRotations = 8;
        return problem;
    }
}  // namespace

TEST(IntermediateTurns, TheRingOfSpheresNeedsOneAndItPassesThroughTheMiddle)
{
    Problem problem = readProblemFile(examplePath("ring_of_spheres.json"));
    ASSERT_EQ(problem.intermediateTurns, 1u);

    problem.intermediateTurns = 0;
    const Solution single = solveProblem(problem, 2);
    ASSERT_FALSE(single.plan.feasible);
    EXPECT_FALSE(single.plan.reason.empty());

    problem.intermediateTurns = 1;
    const Solution turned = solveProblem(problem, 2);
    ASSERT_TRUE(turned.plan.feasible) << turned.plan.reason;
    EXPECT_EQ(insertsWithoutTarget(turned.plan), 1);
    EXPECT_EQ(turned.search.best->intermediateTurns(), 1u);
    const replay::Report report = testing_support::replayInProblem(turned.plan, problem);
    EXPECT_TRUE(report.ok) << report.summary();
    EXPECT_GT(report.minClearance, 0.0);
    // The S: the turn lies inside the ring, nearer its axis than any sphere.
    ASSERT_EQ(report.turningPoints.size(), 1u);
    const Eigen::Vector3d turn = report.turningPoints.front();
    EXPECT_LT((turn.head<2>() - Eigen::Vector2d(0.5, 0.5)).norm(), 0.23 - 0.07);
    EXPECT_FALSE(turned.patternPlan.feasible);
    EXPECT_NE(turned.patternPlan.reason.find("intermediate turns"), std::string::npos);
}

TEST(IntermediateTurns, WaypointsLieOnThePapersPlaneOutsideTheObstacles)
{
    const Problem problem = readProblemFile(examplePath("ring_of_spheres.json"));
    const std::vector<Eigen::Vector3d> waypoints = intermediateWaypoints(problem);
    ASSERT_FALSE(waypoints.empty());
    EXPECT_LE(waypoints.size(), std::size_t(problem.intermediateGrid * problem.intermediateGrid));
    bool centre = false;
    for (const Eigen::Vector3d &w : waypoints)
    {
        EXPECT_EQ(w.z(), 0.8);  // every sphere's centre depth: the paper's plane
        for (const Sphere &s : problem.spheres)
            EXPECT_GT((w - s.center).norm(), s.radius);
        centre = centre || (w.head<2>() - Eigen::Vector2d(0.5, 0.5)).norm() < 1e-12;
    }
    EXPECT_TRUE(centre);
}

TEST(IntermediateTurns, MoreTurnsNeverCostDamageAndEveryPlanReplays)
{
    int improved = 0, rescued = 0, feasible = 0;
    for (std::uint64_t seed = 1; seed <= 24; ++seed)
    {
        const std::size_t targets = 1 + seed % 3;
        Problem problem = tinyProblem(targets, seed % 4, 500 + seed);
        SCOPED_TRACE("seed " + std::to_string(seed));
        double previous = std::numeric_limits<double>::infinity();
        const unsigned most = targets == 1 ? 2u : 1u;
        for (unsigned k = 0; k <= most; ++k)
        {
            problem.intermediateTurns = k;
            const Plan plan = solveProblem(problem, 1).plan;
            if (!plan.feasible)
            {
                EXPECT_TRUE(std::isinf(previous)) << "allowing a turn lost the plan";
                continue;
            }
            ++feasible;
            const replay::Report report = testing_support::replayInProblem(plan, problem);
            EXPECT_TRUE(report.ok) << report.summary();
            EXPECT_LE(plan.tissueDamage, previous);
            improved += plan.tissueDamage < previous && std::isfinite(previous) ? 1 : 0;
            rescued += std::isinf(previous) && k > 0 ? 1 : 0;
            previous = plan.tissueDamage;
        }
    }
    EXPECT_GE(feasible, 30);
    EXPECT_GT(improved, 0);  // turns do shorten paths
    std::cout << "[ INFO     ] " << improved << " plans shortened and " << rescued
              << " problems made feasible by turns\n";
}

TEST(IntermediateTurns, BranchAndBoundAgreesWithBruteForce)
{
    // One to three targets. With one, every first arc is a whole plan: where the best takes a
    // turn, the paper's pattern's best is a plan further down branch and bound's ranking.
    for (std::uint64_t seed = 1; seed <= 9; ++seed)
    {
        Problem problem = tinyProblem(1 + seed % 3, seed % 3, 700 + seed);
        problem.intermediateTurns = 1;
        problem.treeOfArcs = seed % 2 == 0;
        SCOPED_TRACE("seed " + std::to_string(seed));
        problem.orderSearch = OrderSearch::Exhaustive;
        const Solution brute = solveProblem(problem, 1);
        problem.orderSearch = OrderSearch::BranchAndBound;
        const Solution exact = solveProblem(problem, 1);
        EXPECT_EQ(exact.search.maps.minimum, brute.search.maps.minimum);
        ASSERT_EQ(exact.plan.feasible, brute.plan.feasible);
        if (!exact.plan.feasible)
            continue;
        EXPECT_EQ(exact.plan.tissueDamage, brute.plan.tissueDamage);
        ASSERT_EQ(exact.patternPlan.feasible, brute.patternPlan.feasible);
        EXPECT_EQ(exact.patternPlan.tissueDamage, brute.patternPlan.tissueDamage);
        for (const Plan *plan : {&exact.plan, &exact.patternPlan})
            if (plan->feasible)
            {
                const replay::Report report = testing_support::replayInProblem(*plan, problem);
                EXPECT_TRUE(report.ok) << report.summary();
            }
    }
}

TEST(IntermediateTurns, WithNoneTheExamplesAreUnchanged)
{
    // Without intermediate turns both examples give what they gave before turns existed: the
    // paper's pattern (Table I) and the tree of arcs at (0.625, 0.3) with three spins.
    for (const char *name : {"paper_example1.json", "paper_example2.json"})
    {
        SCOPED_TRACE(name);
        const Problem defaults = readProblemFile(examplePath(name));
        ASSERT_EQ(defaults.intermediateTurns, 0u);
        const Solution a = solveProblem(defaults, 2);
        ASSERT_TRUE(a.plan.feasible && a.patternPlan.feasible);
        EXPECT_NEAR(a.patternPlan.tissueDamage, 3.0403, 1e-4);
        EXPECT_NEAR(a.plan.tissueDamage, 3.007134543951821, 1e-9);
        EXPECT_NEAR(a.plan.port.x(), 0.625, 1e-12);
        EXPECT_NEAR(a.plan.port.y(), 0.3, 1e-12);
        EXPECT_EQ(a.plan.turns, 3);
        EXPECT_EQ(a.plan.order, (std::vector<int>{1, 3, 2}));
        EXPECT_EQ(insertsWithoutTarget(a.plan), 0);
    }
}

TEST(IntermediateTurns, WaypointSettingsMatterOnlyWithTurns)
{
    // Example 1 on a 9 x 9 grid. With one turn allowed, turns shorten the path and the waypoint
    // grid (3 or 5 per side) changes the plan; with none, the same two grids give the same plan
    // as each other, with no insertion that ends at a turn.
    Problem base = readProblemFile(examplePath("paper_example1.json"));
    base.ports.nx = base.ports.ny = 9;
    base.rotationSamples = 61;
    base.intermediateRotations = 8;
    auto solveWith = [&base](unsigned turns, unsigned grid) {
        Problem problem = base;
        problem.intermediateTurns = turns;
        problem.intermediateGrid = grid;
        const Solution solution = solveProblem(problem, 2);
        EXPECT_TRUE(solution.plan.feasible) << "turns " << turns << ", grid " << grid;
        if (solution.plan.feasible)
        {
            const replay::Report report = testing_support::replayInProblem(solution.plan, problem);
            EXPECT_TRUE(report.ok) << "turns " << turns << ", grid " << grid << ": " << report.summary();
        }
        return solution;
    };
    const Solution none3 = solveWith(0, 3), none5 = solveWith(0, 5);
    const Solution one3 = solveWith(1, 3), one5 = solveWith(1, 5);
    ASSERT_TRUE(none3.plan.feasible && none5.plan.feasible && one3.plan.feasible && one5.plan.feasible);

    EXPECT_EQ(planToJson(none3.plan), planToJson(none5.plan));
    EXPECT_EQ(planToJson(none3.patternPlan), planToJson(none5.patternPlan));
    EXPECT_EQ(insertsWithoutTarget(none3.plan), 0);

    EXPECT_NE(planToJson(one3.plan), planToJson(one5.plan)) << "the waypoint grid must matter with turns";
    for (const Solution *one : {&one3, &one5})
    {
        EXPECT_LT(one->plan.tissueDamage, none3.plan.tissueDamage - 1e-3);
        EXPECT_GT(insertsWithoutTarget(one->plan), 0);
    }
}
