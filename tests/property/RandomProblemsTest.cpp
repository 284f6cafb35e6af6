// Property battery: seeded random problems (targets, ports, radii, spheres, boxes, needle
// diameters) solved through the problem reader and the solver. Every feasible plan replays
// independently (targets hit, in the tissue, clear of every obstacle) and is the same for one
// and two threads; a search on a finer grid (a superset of the ports and first arcs) never does
// worse. Every infeasible answer has a reason and is cross-checked by that finer search: it
// finds nothing either, or it finds a plan that is real (it replays) and starts from a port or a
// first arc the coarse grid does not hold. Such a plan shows a limit of the grid's resolution,
// not a missed candidate, and the battery counts these cases.
//
// NEEDLEPLAN_PROPERTY_CASES sets the number of problems (default 1000, as in CI; the full
// battery is 20000: NEEDLEPLAN_PROPERTY_CASES=20000 build/tests/test_property).
#include "needleplan/plan/PlanWriter.h"
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/plan/SolverFrame.h"
#include "needleplan/search/Refinement.h"
#include "needleplan/search/SearchSettingsFor.h"
#include "needleplan/solver/ProblemSolver.h"
#include "needleplan/validity/ProblemArcValidator.h"
#include "support/Replay.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <string>

using namespace needleplan;
using nlohmann::json;

namespace
{
    int caseCount()
    {
        const char *text = std::getenv("NEEDLEPLAN_PROPERTY_CASES");
        return text != nullptr ? std::max(1, std::atoi(text)) : 1000;
    }

    class Generator
    {
    public:
        explicit Generator(unsigned seed) : engine_(seed)
        {
        }

        double uniform(double lo, double hi)
        {
            return std::uniform_real_distribution<double>(lo, hi)(engine_);
        }
        int integer(int lo, int hi)
        {
            return std::uniform_int_distribution<int>(lo, hi)(engine_);
        }

        json problem()
        {
            const double depth = uniform(1.0, 2.5);
            const double radius = uniform(0.4, 3.0);
            const double x0 = uniform(0.0, 0.6), y0 = uniform(0.0, 0.6);
            json p;
            p["needle"] = {{"radius", radius}};
            if (integer(0, 3) == 0)
                p["needle"]["diameter"] = uniform(0.0, 0.03);
            p["tissue"] = {{"min", {0.0, 0.0, 0.0}}, {"max", {1.0, 1.0, depth}}};
            p["ports"] = {{"x", {x0, x0 + uniform(0.05, 0.4)}}, {"y", {y0, y0 + uniform(0.05, 0.4)}}, {"z", 0.0},
                          {"grid", {integer(2, 5), integer(2, 5)}}};
            p["search"] = {{"rotation_samples", integer(6, 30)}};
            std::vector<Eigen::Vector3d> targets;
            const int n = integer(1, 3);
            while (int(targets.size()) < n)
            {
                const Eigen::Vector3d t(uniform(0.05, 0.95), uniform(0.05, 0.95), uniform(0.2, depth - 0.05));
                bool apart = true;
                for (const auto &u : targets)
                    apart = apart && (t - u).norm() > 0.05;
                if (apart)
                    targets.push_back(t);
            }
            p["targets"] = json::array();
            for (const auto &t : targets)
                p["targets"].push_back({t.x(), t.y(), t.z()});
            p["obstacles"] = json::array();
            for (int k = integer(0, 3); k > 0; --k)
            {
                const Eigen::Vector3d c(uniform(0, 1), uniform(0, 1), uniform(0.1, depth));
                const double r = uniform(0.03, 0.2);
                if (clearOf(targets, [&](const Eigen::Vector3d &t) { return (t - c).norm() > r + 0.01; }))
                    p["obstacles"].push_back({{"type", "sphere"}, {"center", {c.x(), c.y(), c.z()}}, {"radius", r}});
            }
            if (integer(0, 2) == 0)
            {
                const Eigen::Vector3d lo(uniform(0, 0.9), uniform(0, 0.9), uniform(0.1, depth - 0.1));
                const Eigen::Vector3d hi =
                    lo + Eigen::Vector3d(uniform(0.02, 0.3), uniform(0.02, 0.3), uniform(0.02, 0.3));
                auto outside = [&](const Eigen::Vector3d &t) {
                    return ((t.array() < lo.array() - 0.01) || (t.array() > hi.array() + 0.01)).any();
                };
                if (clearOf(targets, outside))
                    p["obstacles"].push_back(
                        {{"type", "box"}, {"min", {lo.x(), lo.y(), lo.z()}}, {"max", {hi.x(), hi.y(), hi.z()}}});
            }
            return p;
        }

    private:
        template <typename Clear>
        static bool clearOf(const std::vector<Eigen::Vector3d> &targets, Clear clear)
        {
            for (const auto &t : targets)
                if (!clear(t))
                    return false;
            return true;
        }

        std::mt19937_64 engine_;
    };

    /** True if the chain starts from a port and a first-arc rotation of \e coarse. */
    bool startsOnTheCoarseGrid(const InsertionChain &chain, const Problem &coarse)
    {
        bool port = false;
        for (std::size_t p = 0; p < coarse.ports.size(); ++p)
            port = port || coarse.ports.port(p) == chain.port;
        const double k = chain.rotation * double(coarse.rotationSamples) / (2.0 * 3.14159265358979323846);
        return port && std::abs(k - std::round(k)) < 1e-9;
    }

    /** The same problem on a grid holding every port of the original and first arcs holding
        every rotation of the original, and more. */
    json finer(json p)
    {
        for (auto &n : p["ports"]["grid"])
            n = 2 * n.get<int>() - 1;
        p["search"]["rotation_samples"] = 3 * p["search"]["rotation_samples"].get<int>();
        return p;
    }
}  // namespace

TEST(RandomProblems, EveryPlanReplaysAndEveryRefusalHoldsUpOnAFinerGrid)
{
    const int cases = caseCount();
    int feasible = 0, infeasible = 0, resolution = 0;
    for (int i = 0; i < cases; ++i)
    {
        Generator generator(unsigned(1000 + i));
        json document = generator.problem();
        document["search"]["refine"] = i % 4 == 0;  // a quarter also refine off the grid
        SCOPED_TRACE("case " + std::to_string(i) + ": " + document.dump());
        const Problem problem = parseProblem(document.dump());
        const Solution solution = solveProblem(problem, 1);
        const Solution denser = solveProblem(parseProblem(finer(document).dump()), 1);
        if (solution.plan.feasible)
        {
            ++feasible;
            const replay::Report report = replay::replayPlan(json::parse(planToJson(solution.plan)),
                                                             replay::worldFromProblem(document));
            EXPECT_TRUE(report.ok) << report.summary();
            EXPECT_EQ(planToJson(solveProblem(problem, 2).plan), planToJson(solution.plan));
            // The tree of arcs (the default) never does worse than the paper's pattern.
            if (solution.patternPlan.feasible)
            {
                EXPECT_LE(solution.gridPlan.tissueDamage, solution.patternPlan.tissueDamage);
                const replay::Report pattern = replay::replayPlan(json::parse(planToJson(solution.patternPlan)),
                                                                  replay::worldFromProblem(document));
                EXPECT_TRUE(pattern.ok) << pattern.summary();
            }
            else
                EXPECT_FALSE(solution.patternPlan.reason.empty());
            ASSERT_TRUE(denser.plan.feasible);
            EXPECT_LE(denser.gridPlan.tissueDamage, solution.gridPlan.tissueDamage);
            // Refinement never worsens the grid's result (and the replay above checked it), nor
            // the cyclic coordinate descent it once was (refineChain, run here from the grid's best).
            EXPECT_LE(solution.plan.tissueDamage, solution.gridPlan.tissueDamage);
            if (problem.refine && solution.search.best && isIdentityFrame(problem.portFrame) &&
                problem.maxPunctures == 1)
            {
                const auto validator = makeArcValidator(problem);
                const MultiTargetSearch search(problem.radius, problem.targets, validator.get(),
                                               searchSettingsFor(problem, 1));
                const Refinement descent = refineChain(search, *solution.search.best, problem.ports);
                EXPECT_LE(solution.plan.tissueDamage, descent.refinedDamage * (1.0 + 1e-12));
            }
        }
        else
        {
            ++infeasible;
            EXPECT_FALSE(solution.plan.reason.empty());
            if (!denser.plan.feasible)
                continue;
            ++resolution;
            EXPECT_FALSE(startsOnTheCoarseGrid(*denser.search.best, problem))
                << "the coarse search missed a plan from one of its own ports and first arcs";
            const replay::Report report = replay::replayPlan(json::parse(planToJson(denser.plan)),
                                                             replay::worldFromProblem(document));
            EXPECT_TRUE(report.ok) << report.summary();
        }
    }
    std::printf("%d random problems: %d feasible (replayed), %d infeasible (%d confirmed by a finer grid, %d found "
                "feasible only between the coarse grid's ports or first arcs)\n",
                cases, feasible, infeasible, infeasible - resolution, resolution);
    EXPECT_GT(feasible, cases / 4);
}
