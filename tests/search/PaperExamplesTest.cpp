// The paper's Table I, its Fig. 11 baselines, and the search's invariants on Example 1 and 2.
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/plan/ProblemWriter.h"
#include "needleplan/solver/ProblemSolver.h"
#include "support/PlanChecks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace needleplan;
using testing_support::examplePath;
using testing_support::replayLibraryPlan;

namespace
{
    const std::vector<int> kPaperOrder = {2, 1, 3};

    class PaperExample1 : public ::testing::Test
    {
    protected:
        static void SetUpTestSuite()
        {
            problem_ = new Problem(readProblemFile(examplePath("paper_example1.json")));
            problem_->treeOfArcs = false;  // Table I is the paper's pattern; the tree has its own tests
            solution_ = new Solution(solveProblem(*problem_, 2));
            world_ = new replay::World(replay::worldFromProblemFile(examplePath("paper_example1.json")));
        }
        static void TearDownTestSuite()
        {
            delete problem_;
            delete solution_;
            delete world_;
        }
        static Problem *problem_;
        static Solution *solution_;
        static replay::World *world_;
    };
    Problem *PaperExample1::problem_ = nullptr;
    Solution *PaperExample1::solution_ = nullptr;
    replay::World *PaperExample1::world_ = nullptr;

    bool sameMaps(const DamageMaps &a, const DamageMaps &b)
    {
        return a.perOrder == b.perOrder && a.minimum == b.minimum && a.bestOrder == b.bestOrder;
    }
}  // namespace

TEST_F(PaperExample1, ReproducesTableOneOrderAndTotal)
{
    const Plan &plan = solution_->plan;
    ASSERT_TRUE(plan.feasible);
    EXPECT_EQ(plan.order, kPaperOrder);
    EXPECT_NEAR(plan.tissueDamage, 3.0403, 1e-3);
    EXPECT_EQ(plan.turns, 2);
    EXPECT_EQ(plan.punctures, 1);
    // The grid optimum lands on one of the two neighbouring ports NOTES.md names.
    EXPECT_NEAR(plan.port.x(), 0.55, 1e-12);
    EXPECT_TRUE(std::abs(plan.port.y() - 0.45) < 1e-12 || std::abs(plan.port.y() - 0.425) < 1e-12);
    const replay::Report report = replayLibraryPlan(plan, *world_);
    EXPECT_TRUE(report.ok) << report.summary();
    EXPECT_NEAR(report.tissueDamage, 3.0403, 1e-3);
}

TEST_F(PaperExample1, FirstInsertionAtThePapersPort)
{
    const SearchSettings settings = settingsFor(*problem_, 1);
    const MultiTargetSearch search(problem_->radius, problem_->targets, nullptr, settings);
    const auto chain = search.bestChain(Eigen::Vector3d(0.55, 0.45, 0.0), {1, 0, 2});
    ASSERT_TRUE(chain.has_value());
    EXPECT_NEAR(chain->arcs[0].arc.length(), 1.4747, 1e-3);
    EXPECT_NEAR(chain->damage(), 3.0403, 1e-3);
    const replay::Report report = replayLibraryPlan(Plan::fromChain(*chain), *world_);
    EXPECT_TRUE(report.ok) << report.summary();
}

TEST_F(PaperExample1, IndependentInsertionBaselines)
{
    ASSERT_TRUE(solution_->flexibleBaseline.feasible());
    ASSERT_TRUE(solution_->straightBaseline.feasible());
    EXPECT_NEAR(solution_->flexibleBaseline.total(), 4.72, 0.01);
    EXPECT_NEAR(solution_->straightBaseline.total(), 4.5, 1e-12);
    // Each flexible insertion comes from the port straight above its target (NOTES.md).
    for (std::size_t t = 0; t < problem_->targets.size(); ++t)
        EXPECT_LT((solution_->flexibleBaseline.insertions[t].port.head<2>() - problem_->targets[t].head<2>()).norm(),
                  1e-12);
}

TEST_F(PaperExample1, EveryOrdersBestPlanAtTheOptimumReplays)
{
    const MultiTargetSearch search(problem_->radius, problem_->targets, nullptr, settingsFor(*problem_, 1));
    const Eigen::Vector3d port = solution_->plan.port;
    for (const auto &order : search.orders())
    {
        const auto chain = search.bestChain(port, order);
        ASSERT_TRUE(chain.has_value()) << orderLabel(order);
        const replay::Report report = replayLibraryPlan(Plan::fromChain(*chain), *world_);
        EXPECT_TRUE(report.ok) << orderLabel(order) << ": " << report.summary();
        EXPECT_GE(chain->damage(), solution_->plan.tissueDamage - 1e-12);
    }
}

TEST_F(PaperExample1, ReachabilityFilterNeverChangesTheMaps)
{
    Problem unfiltered = *problem_;
    unfiltered.reachabilityFilter = !problem_->reachabilityFilter;
    const Solution other = solveProblem(unfiltered, 2);
    EXPECT_TRUE(sameMaps(solution_->search.maps, other.search.maps));
    EXPECT_EQ(planToJson(solution_->plan), planToJson(other.plan));
}

TEST_F(PaperExample1, ThreadCountNeverChangesTheResult)
{
    const Solution single = solveProblem(*problem_, 1);
    EXPECT_TRUE(sameMaps(solution_->search.maps, single.search.maps));
    EXPECT_EQ(planToJson(solution_->plan), planToJson(single.plan));
}

TEST_F(PaperExample1, MinimumMapIsTheMinimumOverOrders)
{
    const DamageMaps &maps = solution_->search.maps;
    for (std::size_t p = 0; p < maps.minimum.size(); ++p)
    {
        double least = INFINITY;
        for (const auto &map : maps.perOrder)
            least = std::min(least, map[p]);
        EXPECT_EQ(maps.minimum[p], least);
        EXPECT_GE(maps.minimum[p], solution_->plan.tissueDamage);
    }
}

TEST(PaperExample2, SphereLeavesTheOptimumButCutsGapsIntoTheMap)
{
    Problem problem = readProblemFile(examplePath("paper_example2.json"));
    problem.treeOfArcs = false;
    const Solution solution = solveProblem(problem, 2);
    ASSERT_TRUE(solution.plan.feasible);
    EXPECT_EQ(solution.plan.order, kPaperOrder);
    // The obstacle lies far from the Example 1 optimum, so an exact planner finds it again.
    Problem free = problem;
    free.spheres.clear();
    const Solution unobstructed = solveProblem(free, 2);
    EXPECT_EQ(solution.plan.tissueDamage, unobstructed.plan.tissueDamage);
    const replay::Report report =
        replayLibraryPlan(solution.plan, replay::worldFromProblemFile(examplePath("paper_example2.json")));
    EXPECT_TRUE(report.ok) << report.summary();
    EXPECT_GT(report.minClearance, 0.0);
    int gaps = 0, changed = 0;
    for (std::size_t p = 0; p < solution.search.maps.minimum.size(); ++p)
    {
        gaps += std::isinf(solution.search.maps.minimum[p]) && std::isfinite(unobstructed.search.maps.minimum[p]);
        changed += solution.search.maps.minimum[p] > unobstructed.search.maps.minimum[p];
        EXPECT_GE(solution.search.maps.minimum[p], unobstructed.search.maps.minimum[p]);
    }
    EXPECT_GT(gaps, 0);  // the paper's Fig. 13: ports whose every path hits the sphere
    EXPECT_GT(changed, gaps);
}

TEST(PaperExample1Translated, GivesTheSamePlanUpToTheOffsetLimitAndIsRefusedBeyond)
{
    // Example 1 moved away from the origin, up to limit::kMaxOffsetInRadii R: the same order and
    // damage, and the plan replays in the moved problem's coordinates. Beyond the limit (plans
    // fail to round-off from about 1e6 R) the problem is refused.
    Problem base = readProblemFile(examplePath("paper_example1.json"));
    base.ports.nx = base.ports.ny = 9;
    base.rotationSamples = 61;
    const Solution near = solveProblem(base, 2);
    ASSERT_TRUE(near.plan.feasible) << near.plan.reason;
    const Eigen::Vector3d direction(1.0, -0.7, 0.4);
    const auto moved = [&](double offsetInRadii) {
        const Eigen::Vector3d shift = offsetInRadii * base.radius * direction;
        Problem p = base;
        for (Eigen::Vector3d &t : p.targets)
            t += shift;
        p.ports.xMin += shift.x();
        p.ports.xMax += shift.x();
        p.ports.yMin += shift.y();
        p.ports.yMax += shift.y();
        p.ports.z += shift.z();
        p.tissue->min += shift;
        p.tissue->max += shift;
        p.reference.reset();
        return p;
    };
    for (double offset : {1e2, 1e3, 1e4, 0.99e5})
    {
        const Problem far = parseProblem(problemToJson(moved(offset)), "moved", ".");
        const Solution solution = solveProblem(far, 2);
        ASSERT_TRUE(solution.plan.feasible) << "offset " << offset << ": " << solution.plan.reason;
        EXPECT_EQ(solution.plan.order, near.plan.order) << "offset " << offset;
        EXPECT_NEAR(solution.plan.tissueDamage, near.plan.tissueDamage, 1e-9 * near.plan.tissueDamage)
            << "offset " << offset;
        const replay::Report report = testing_support::replayInProblem(solution.plan, far);
        EXPECT_TRUE(report.ok) << "offset " << offset << ": " << report.summary();
        EXPECT_LE(report.maxTargetError, 1e-9 * far.radius) << "offset " << offset;
    }
    try
    {
        parseProblem(problemToJson(moved(1.01e5)), "moved", ".");
        ADD_FAILURE() << "a problem beyond the offset limit was accepted";
    }
    catch (const ProblemError &e)
    {
        EXPECT_NE(std::string(e.what()).find("field 'targets[0] ("), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("R from the origin, more than the limit of 100000 R"), std::string::npos)
            << e.what();
    }
    Problem farPorts = base;
    farPorts.ports.xMax = 2e5 * base.radius;
    farPorts.reference.reset();
    try
    {
        parseProblem(problemToJson(farPorts), "far ports", ".");
        ADD_FAILURE() << "a port beyond the offset limit was accepted";
    }
    catch (const ProblemError &e)
    {
        EXPECT_NE(std::string(e.what()).find("field 'ports': lies 200000 R from the origin"), std::string::npos)
            << e.what();
    }
}
