// The tree of arcs: later arcs may start on any arc the needle can retract to. It never does
// worse than the paper's pattern, and on Example 1 it does better (NOTES.md: about 3.0071).
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/solver/ProblemSolver.h"
#include "support/PlanChecks.h"

#include <gtest/gtest.h>

using namespace needleplan;
using testing_support::examplePath;
using testing_support::replayLibraryPlan;

TEST(TreeOfArcs, ExampleOneBranchesTwiceFromTheFirstArcWithLessDamage)
{
    const Problem problem = readProblemFile(examplePath("paper_example1.json"));
    ASSERT_TRUE(problem.treeOfArcs);  // the default
    const Solution solution = solveProblem(problem, 2);
    const Plan &tree = solution.plan;
    ASSERT_TRUE(tree.feasible);
    EXPECT_NEAR(tree.tissueDamage, 3.0071, 1e-4);
    EXPECT_LT(tree.tissueDamage, solution.patternPlan.tissueDamage - 0.03);
    EXPECT_NEAR(solution.patternPlan.tissueDamage, 3.0403, 1e-4);
    // P1 first, then the two others each from its own turning point on arc 1.
    EXPECT_EQ(tree.order.front(), 1);
    const InsertionChain &chain = *solution.search.best;
    ASSERT_TRUE(chain.isTree());
    EXPECT_EQ(chain.parent(1), 0);
    EXPECT_EQ(chain.parent(2), 0);
    EXPECT_EQ(tree.turns, 3);  // two spins and the spin back past the second arc's
    const replay::Report report = replayLibraryPlan(tree, replay::worldFromProblemFile(examplePath("paper_example1.json")));
    EXPECT_TRUE(report.ok) << report.summary();
    EXPECT_NEAR(report.tissueDamage, tree.tissueDamage, 1e-12);
}

TEST(TreeOfArcs, TheOptionOffIsThePapersPatternExactly)
{
    Problem problem = readProblemFile(examplePath("paper_example1.json"));
    problem.treeOfArcs = false;
    const Solution pattern = solveProblem(problem, 2);
    EXPECT_EQ(planToJson(pattern.plan), planToJson(pattern.patternPlan));
    EXPECT_FALSE(pattern.search.best->isTree());
    problem.treeOfArcs = true;
    EXPECT_EQ(planToJson(solveProblem(problem, 2).patternPlan), planToJson(pattern.plan));
}

TEST(TreeOfArcs, NeverWorseThanThePatternOnEveryPortAndOrder)
{
    const Problem problem = readProblemFile(examplePath("paper_example2.json"));
    Problem pattern = problem;
    pattern.treeOfArcs = false;
    const Solution tree = solveProblem(problem, 2), paper = solveProblem(pattern, 2);
    for (std::size_t o = 0; o < tree.search.maps.perOrder.size(); ++o)
        for (std::size_t p = 0; p < tree.search.maps.minimum.size(); ++p)
            EXPECT_LE(tree.search.maps.perOrder[o][p], paper.search.maps.perOrder[o][p]);
    const replay::Report report = replayLibraryPlan(tree.plan, replay::worldFromProblemFile(examplePath("paper_example2.json")));
    EXPECT_TRUE(report.ok) << report.summary();
}

TEST(Refinement, MovesExampleOneOffTheGridWithLessDamageAndTheSamePattern)
{
    Problem problem = readProblemFile(examplePath("paper_example1.json"));
    problem.refine = true;
    const Solution solution = solveProblem(problem, 2);
    ASSERT_TRUE(solution.plan.feasible);
    EXPECT_LT(solution.plan.tissueDamage, solution.gridPlan.tissueDamage);
    EXPECT_NE(solution.plan.port, solution.gridPlan.port);
    EXPECT_EQ(solution.plan.order, solution.gridPlan.order);
    EXPECT_GE(solution.plan.port.x(), problem.ports.xMin);
    EXPECT_LE(solution.plan.port.x(), problem.ports.xMax);
    const replay::Report report =
        replayLibraryPlan(solution.plan, replay::worldFromProblemFile(examplePath("paper_example1.json")));
    EXPECT_TRUE(report.ok) << report.summary();
}
