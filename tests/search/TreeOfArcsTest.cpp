// The tree of arcs: later arcs may start on any arc the needle can retract to. It never does
// worse than the paper's pattern, and on Example 1 it does better (NOTES.md: about 3.0071).
#include "needleplan/geometry/TipFrame.h"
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
    // The spin back is the second arc's spin negated, to the bit (docs/format.md, "Plan").
    std::vector<double> spins;
    for (const PlanStep &step : tree.steps)
        if (step.action == PlanStep::Action::Spin)
            spins.push_back(step.value);
    ASSERT_EQ(spins.size(), 3u);
    EXPECT_EQ(spins[1], -spins[0]);
    const replay::Report report =
        replayLibraryPlan(tree, replay::worldFromProblemFile(examplePath("paper_example1.json")));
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
    const replay::Report report =
        replayLibraryPlan(tree.plan, replay::worldFromProblemFile(examplePath("paper_example2.json")));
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
    // The certificate beside it: below the refined plan, above the first arc alone.
    ASSERT_TRUE(solution.certificate);
    EXPECT_LE(solution.certificate->lowerBound, solution.plan.tissueDamage);
    EXPECT_GT(solution.certificate->lowerBound, 1.4);
    // Without refinement, none.
    problem.refine = false;
    EXPECT_FALSE(solveProblem(problem, 2).certificate);
}

namespace
{
    /** Checks \e chain's records against its geometry: arc 0 leaves the port, every later arc
        leaves its startsOn arc (an earlier one) at turnParam with that arc's heading and the bevel
        turned by spin, an arc with a target ends on it, and the targets in sequence are the order. */
    void expectRecordsDescribeTheChain(const InsertionChain &chain, const std::vector<Eigen::Vector3d> &targets)
    {
        ASSERT_FALSE(chain.arcs.empty());
        const ChainArc &first = chain.arcs[0];
        EXPECT_EQ(first.startsOn, -1);
        EXPECT_EQ(first.turnParam, 0.0);
        EXPECT_EQ(first.spin, 0.0);
        EXPECT_LT((first.arc.start() - chain.port).norm(), 1e-9);
        std::vector<int> reached;
        std::size_t turns = 0;
        for (std::size_t k = 0; k < chain.arcs.size(); ++k)
        {
            const ChainArc &a = chain.arcs[k];
            if (k > 0)
            {
                ASSERT_GE(a.startsOn, 0) << "arc " << k;
                ASSERT_LT(a.startsOn, int(k)) << "arc " << k;
                EXPECT_EQ(chain.parent(k), a.startsOn);
                TipFrame turn = chain.arcs[std::size_t(a.startsOn)].arc.frameAt(a.turnParam);
                turn.spin(a.spin);
                const TipFrame start = a.arc.frameAt(0.0);
                EXPECT_LT((turn.position() - start.position()).norm(), 1e-9) << "arc " << k;
                EXPECT_LT((turn.heading() - start.heading()).norm(), 1e-9) << "arc " << k;
                EXPECT_LT((turn.bevel() - start.bevel()).norm(), 1e-9) << "arc " << k;
            }
            EXPECT_EQ(chain.targetOf(k), a.target);
            if (a.target >= 0)
            {
                reached.push_back(a.target);
                EXPECT_LT((a.arc.end() - targets[std::size_t(a.target)]).norm(), 1e-9) << "arc " << k;
            }
            else
                ++turns;
        }
        EXPECT_EQ(reached, chain.order);
        EXPECT_EQ(chain.intermediateTurns(), turns);
    }
}  // namespace

TEST(InsertionChain, EachArcsRecordSaysWhereItStartsAndWhatItReaches)
{
    // Example 1 as a tree (arcs 1 and 2 both start on arc 0) and in the paper's pattern (each
    // arc on the one before), and the ring of spheres, whose target is reached after a turn.
    const Problem example1 = readProblemFile(examplePath("paper_example1.json"));
    const Solution solution = solveProblem(example1, 2);
    ASSERT_TRUE(solution.search.best && solution.search.bestPattern);
    const InsertionChain &tree = *solution.search.best;
    expectRecordsDescribeTheChain(tree, example1.targets);
    ASSERT_EQ(tree.arcs.size(), 3u);
    EXPECT_EQ(tree.arcs[1].startsOn, 0);
    EXPECT_EQ(tree.arcs[2].startsOn, 0);
    const InsertionChain &pattern = *solution.search.bestPattern;
    expectRecordsDescribeTheChain(pattern, example1.targets);
    EXPECT_FALSE(pattern.isTree());
    for (std::size_t k = 1; k < pattern.arcs.size(); ++k)
        EXPECT_EQ(pattern.arcs[k].startsOn, int(k) - 1);

    const Problem ring = readProblemFile(examplePath("ring_of_spheres.json"));
    const Solution turned = solveProblem(ring, 2);
    ASSERT_TRUE(turned.search.best);
    const InsertionChain &legs = *turned.search.best;
    expectRecordsDescribeTheChain(legs, ring.targets);
    ASSERT_EQ(legs.arcs.size(), 2u);
    EXPECT_EQ(legs.arcs[0].target, -1);
    EXPECT_EQ(legs.arcs[1].target, 0);
    EXPECT_EQ(legs.arcs[1].startsOn, 0);
    EXPECT_DOUBLE_EQ(legs.arcs[1].turnParam, legs.arcs[0].arc.angle);  // at the end of the leg
}
