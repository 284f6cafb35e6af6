// The curvature-aware bounds: curvatureAwareDamageBound is never below remainingDamageBound and
// never above the damage the best chains of seeded problems actually insert after each of their
// arcs; and the searches that cut by them (branch and bound and the exhaustive search, with
// intermediate turns, with and without obstacles) give bit for bit the same chains and maps with
// SearchSettings::curvatureBounds off. Every plan compared also replays independently.
#include "CandidateTree.h"

#include "needleplan/geometry/Angles.h"
#include "needleplan/Limits.h"
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/plan/ProblemWriter.h"
#include "needleplan/plan/RandomProblem.h"
#include "needleplan/search/AnalyticArcValidator.h"
#include "needleplan/search/MultiTargetSearch.h"
#include "needleplan/search/NextTargetBound.h"
#include "needleplan/search/RemainingDamageBound.h"
#include "needleplan/search/SearchSettingsFor.h"
#include "needleplan/solver/ProblemSolver.h"
#include "support/PlanChecks.h"

#include <gtest/gtest.h>

#include <algorithm>

using namespace needleplan;

namespace
{
    Problem seeded(std::size_t targets, std::size_t spheres, std::uint64_t seed, unsigned grid, unsigned rotations)
    {
        RandomProblemSpec spec;
        spec.targets = targets;
        spec.spheres = spheres;
        spec.seed = seed;
        spec.ports.nx = spec.ports.ny = grid;
        spec.rotationSamples = rotations;
        return parseProblem(problemToJson(randomProblem(spec)), "random problem");
    }

    SearchResult search(const Problem &problem, const AnalyticArcValidator &validator, OrderSearch mode,
                        bool curvatureBounds, unsigned threads = 2)
    {
        SearchSettings settings = settingsFor(problem, threads);
        settings.orderSearch = mode;
        settings.curvatureBounds = curvatureBounds;
        return MultiTargetSearch(problem.radius, problem.targets, &validator, settings).run(problem.ports);
    }

    void expectSameChain(const std::optional<InsertionChain> &a, const std::optional<InsertionChain> &b)
    {
        ASSERT_EQ(a.has_value(), b.has_value());
        if (!a)
            return;
        EXPECT_EQ(a->damage(), b->damage());
        EXPECT_EQ(a->order, b->order);
        EXPECT_EQ(a->port, b->port);
        EXPECT_EQ(a->rotation, b->rotation);
        ASSERT_EQ(a->arcs.size(), b->arcs.size());
        for (std::size_t k = 0; k < a->arcs.size(); ++k)
        {
            EXPECT_EQ(a->arcs[k].arc.angle, b->arcs[k].arc.angle);
            EXPECT_EQ(a->arcs[k].turnParam, b->arcs[k].turnParam);
            EXPECT_EQ(a->arcs[k].startsOn, b->arcs[k].startsOn);
        }
    }

    void expectSameResult(const SearchResult &a, const SearchResult &b)
    {
        expectSameChain(a.best, b.best);
        expectSameChain(a.bestPattern, b.bestPattern);
        EXPECT_EQ(a.maps.orders, b.maps.orders);
        EXPECT_EQ(a.maps.perOrder, b.maps.perOrder);
        EXPECT_EQ(a.maps.minimum, b.maps.minimum);
    }

    /** Every field of the nodes from \e from on that a search reads, in order. */
    std::vector<double> nodesFrom(const detail::CandidateTree &tree, std::size_t from)
    {
        std::vector<double> fields;
        for (std::size_t n = from; n < tree.nodes.size(); ++n)
        {
            const detail::CandidateTree::Node &node = tree.nodes[n];
            const Arc &arc = node.arc;
            fields.insert(fields.end(), {arc.center.x(), arc.center.y(), arc.center.z(), arc.e1.x(), arc.e1.y(),
                                         arc.e1.z(), arc.e2.x(), arc.e2.y(), arc.e2.z(), arc.angle, node.cost,
                                         node.turnParam, double(node.target), double(node.parent),
                                         double(node.branchFrom), double(node.spins)});
        }
        return fields;
    }

    /** The damage inserted after arc \e k of \e chain. */
    double damageAfter(const InsertionChain &chain, std::size_t k)
    {
        double after = 0.0;
        for (std::size_t j = k + 1; j < chain.arcs.size(); ++j)
            after += chain.arcs[j].arc.length() + chain.arcs[j].straight;
        return after;
    }
}  // namespace

TEST(CurvatureBounds, AreValidAlongTheBestChainsAndNeverBelowTheSteinerBound)
{
    std::size_t checked = 0, tighter = 0;
    for (std::uint64_t seed = 1; seed <= 6; ++seed)
        for (bool tree : {false, true})
        {
            Problem problem = seeded(4, 0, 300 + seed, 3, 36);
            problem.treeOfArcs = tree;
            const AnalyticArcValidator validator(problem.ports.z, problem.tissue, problem.spheres, problem.radius);
            const SearchResult result = search(problem, validator, OrderSearch::Exhaustive, true);
            ASSERT_TRUE(result.best);
            const InsertionChain &chain = *result.best;
            for (std::size_t k = 0; k + 1 < chain.arcs.size(); ++k)
            {
                // Later arcs start on arcs 0..k (the whole arcs: a superset of the channel, so
                // the bound from it is lower still) or on later ones.
                std::vector<Arc> channel;
                for (std::size_t j = 0; j <= k; ++j)
                    channel.push_back(chain.arcs[j].arc);
                std::vector<Eigen::Vector3d> remaining;
                for (std::size_t j = k + 1; j < chain.arcs.size(); ++j)
                    remaining.push_back(problem.targets[std::size_t(chain.arcs[j].target)]);
                const double steiner = remainingDamageBound(channel, remaining);
                const double curved = curvatureAwareDamageBound(channel, {}, remaining, problem.radius);
                EXPECT_GE(curved, steiner) << seed;
                EXPECT_LE(curved, damageAfter(chain, k) * (1.0 + 1e-12)) << seed << " after arc " << k;
                ++checked;
                tighter += curved > steiner * (1.0 + 1e-6) ? 1 : 0;
            }
        }
    EXPECT_GT(checked, 30u);
    EXPECT_GT(tighter, 0u);  // the curvature adds something somewhere
}

TEST(CurvatureBounds, CutNothingThatWinsWithIntermediateTurnsAndObstacles)
{
    for (std::uint64_t seed = 1; seed <= 4; ++seed)
    {
        // Seed 4 takes two turns a target: legs from legs.
        Problem problem = seeded(3, seed == 1 ? 0 : 3, 700 + seed, 2, seed == 4 ? 4 : 12);
        problem.intermediateTurns = seed == 4 ? 2 : 1;
        problem.intermediateGrid = 3;
        problem.intermediateRotations = 6;
        problem.treeOfArcs = seed == 2;
        const AnalyticArcValidator validator(problem.ports.z, problem.tissue, problem.spheres, problem.radius);
        for (OrderSearch mode : {OrderSearch::BranchAndBound, OrderSearch::Exhaustive})
        {
            const SearchResult on = search(problem, validator, mode, true);
            const SearchResult off = search(problem, validator, mode, false);
            SCOPED_TRACE(testing::Message() << "seed " << seed << " mode " << int(mode));
            expectSameResult(on, off);
            if (seed == 1)
                EXPECT_EQ(on.maps.minimum, search(problem, validator, mode, true, 1).maps.minimum);
        }
    }
}

TEST(CurvatureBounds, TheCutsOnPathsThroughWaypointsDropOnlyWhatTheKeyPutsAboveTheCeiling)
{
    // addChildren() drops a path through waypoints that costs more than its ceiling; the cuts
    // (the legs' length budget, leastPathLength, NextTargetBound) may only leave out, before
    // their turning points are found, paths whose every completion costs more: each one the
    // cost alone or the key (cost plus the remaining damage bound, which branch and bound cuts
    // by) puts above the ceiling. So with the cuts on, the children are those with the cuts off,
    // node for node and in order, less some whose key is above the ceiling. Here at ceilings
    // set to the very cost of a child (which is kept), from roots and from their children (the
    // last target: no later targets), with one and two turns a target.
    std::size_t compared = 0, atCeiling = 0, throughWaypoints = 0, dropped = 0;
    for (const unsigned turns : {1u, 2u})
    {
        Problem problem = seeded(3, 3, 800 + turns, 2, turns == 1 ? 8 : 3);
        problem.intermediateTurns = turns;
        problem.intermediateGrid = 3;
        problem.intermediateRotations = turns == 1 ? 6 : 3;
        const AnalyticArcValidator validator(problem.ports.z, problem.tissue, problem.spheres, problem.radius);
        SearchSettings on = settingsFor(problem, 1);
        SearchSettings off = on;
        off.curvatureBounds = false;
        const detail::ChainGrowth cut(problem.radius, problem.targets, &validator, on);
        const detail::ChainGrowth uncut(problem.radius, problem.targets, &validator, off);
        std::vector<double> rotations;
        for (unsigned k = 0; k < on.rotationSamples; ++k)
            rotations.push_back(rotationSample(k, on.rotationSamples));
        struct Child
        {
            std::vector<double> nodes;  // the child's and those of the legs it came through
            double key{0.0};
        };
        auto grow = [&](const detail::ChainGrowth &growth, detail::CandidateTree &tree, int node, int target,
                        double ceiling) {
            const std::size_t mark = tree.nodes.size();
            std::vector<int> added;
            growth.addChildren(tree, node, target, added, ceiling);
            std::vector<Child> children;
            for (int child : added)
            {
                std::size_t from = std::size_t(child);
                while (tree[int(from)].parent >= int(mark))
                    from = std::size_t(tree[int(from)].parent);
                detail::CandidateTree path;  // its links within it relative to its first node
                for (std::size_t n = from; n <= std::size_t(child); ++n)
                {
                    detail::CandidateTree::Node copy = tree.nodes[n];
                    for (int *link : {&copy.parent, &copy.branchFrom})
                        if (*link >= int(from))
                            *link = 1000000 + (*link - int(from));
                    path.nodes.push_back(copy);
                }
                const double bound = uncut.remainingBound(tree, child);
                children.push_back({nodesFrom(path, 0), tree[child].cost + bound * (1.0 - limit::kBoundSlack)});
                atCeiling += tree[child].cost == ceiling ? 1 : 0;
                throughWaypoints += tree[child].parent >= int(mark) ? 1 : 0;
            }
            tree.truncate(mark);
            return children;
        };
        auto compareAt = [&](detail::CandidateTree &tree, int node, int target) {
            const std::size_t mark = tree.nodes.size();
            std::vector<int> all;
            uncut.addChildren(tree, node, target, all);
            // The ceilings: children's costs, which keep them, and children's keys, which keep
            // those with targets after them that the cut may not drop.
            std::vector<double> costs, keys;
            for (int child : all)
            {
                costs.push_back(tree[child].cost);
                keys.push_back(tree[child].cost + uncut.remainingBound(tree, child) * (1.0 - limit::kBoundSlack));
            }
            tree.truncate(mark);
            std::sort(costs.begin(), costs.end());
            std::sort(keys.begin(), keys.end());
            for (const double fraction : {0.0, 0.3, 0.6, -0.2, -0.5, -0.8})
            {
                if (costs.empty())
                    break;
                const std::vector<double> &from = fraction < 0.0 ? keys : costs;
                const double ceiling = from[std::size_t(std::abs(fraction) * double(from.size() - 1))];
                const std::vector<Child> expected = grow(uncut, tree, node, target, ceiling);
                const std::vector<Child> got = grow(cut, tree, node, target, ceiling);
                std::size_t k = 0;
                for (const Child &child : expected)
                {
                    if (k < got.size() && got[k].nodes == child.nodes)
                    {
                        ++k;
                        continue;
                    }
                    EXPECT_GT(child.key, ceiling) << "turns " << turns << ": a child the key keeps was cut";
                    ++dropped;
                }
                EXPECT_EQ(k, got.size()) << "turns " << turns << ": a child the search without cuts has not";
                ++compared;
            }
        };
        for (std::size_t p = 0; p < problem.ports.size(); p += 3)
        {
            detail::CandidateTree tree;
            std::vector<int> roots;
            uncut.addRoots(tree, problem.ports.port(p), 0, 1, rotations, roots);
            for (std::size_t k = 0; k < roots.size(); k += turns == 1 ? 7 : 23)
            {
                compareAt(tree, roots[k], 1);
                std::vector<int> children;
                uncut.addChildren(tree, roots[k], 1, children);
                for (std::size_t c = 0; c < children.size(); c += 5)
                    compareAt(tree, children[c], 2);
            }
        }
    }
    EXPECT_GT(compared, 100u);
    EXPECT_GT(atCeiling, 50u);          // children right at the ceiling, kept
    EXPECT_GT(throughWaypoints, 100u);  // and paths through waypoints among them
    EXPECT_GT(dropped, 20u);            // children cut for the targets after them
}

TEST(CurvatureBounds, TheNextTargetBoundIsNeverAboveAPathThroughWaypointsAndTheKeyAfterIt)
{
    // NextTargetBound from the start of each path through a waypoint to the next target must
    // be at most the path's length plus remainingDamageBound after it (so that a cut by it drops
    // only what the key puts above a ceiling): on every such child of every root, tree of arcs
    // and pattern, 3 and 4 targets. It is also close enough to matter.
    std::size_t paths = 0;
    double tightest = 0.0;
    for (const std::uint64_t seed : {801u, 802u, 803u})
        for (const bool treeOfArcs : {true, false})
        {
            Problem problem = seeded(seed == 803 ? 4 : 3, 2, seed, 2, 8);
            problem.intermediateTurns = 1;
            problem.intermediateGrid = 3;
            problem.intermediateRotations = 6;
            problem.treeOfArcs = treeOfArcs;
            const AnalyticArcValidator validator(problem.ports.z, problem.tissue, problem.spheres, problem.radius);
            const SearchSettings settings = settingsFor(problem, 1);
            const detail::ChainGrowth growth(problem.radius, problem.targets, &validator, settings);
            std::vector<double> rotations;
            for (unsigned k = 0; k < settings.rotationSamples; ++k)
                rotations.push_back(rotationSample(k, settings.rotationSamples));
            const unsigned all = (1u << unsigned(problem.targets.size())) - 1u;
            for (std::size_t p = 0; p < problem.ports.size(); ++p)
            {
                detail::CandidateTree tree;
                std::vector<int> roots;
                growth.addRoots(tree, problem.ports.port(p), 0, 1, rotations, roots);
                for (int root : roots)
                {
                    const std::size_t mark = tree.nodes.size();
                    std::vector<int> children;
                    growth.addChildren(tree, root, 1, children);
                    const NextTargetBound bound(growth.startArcs(tree, root), problem.targets, 1,
                                                all & ~tree.reachedMask(root) & ~2u);
                    for (int child : children)
                    {
                        int first = child;
                        while (tree[first].parent >= int(mark))
                            first = tree[first].parent;
                        if (first == child)
                            continue;  // no waypoint
                        const double after = tree[child].cost - tree[root].cost + growth.remainingBound(tree, child);
                        const double lower = bound.from(tree[first].arc.start());
                        ASSERT_LE(lower, after * (1.0 + 1e-12)) << "seed " << seed << ", port " << p;
                        tightest = std::max(tightest, lower / after);
                        ++paths;
                    }
                    tree.truncate(mark);
                }
            }
        }
    EXPECT_GT(paths, 1000u);
    EXPECT_GT(tightest, 0.8);
}

TEST(CurvatureBounds, ThePlansOfIntermediateTurnsReplay)
{
    Problem problem = seeded(3, 2, 811, 2, 12);
    problem.intermediateTurns = 1;
    problem.intermediateGrid = 3;
    problem.intermediateRotations = 6;
    const Solution solution = solveProblem(problem, 2);
    ASSERT_TRUE(solution.plan.feasible) << solution.plan.reason;
    const replay::Report report = testing_support::replayInProblem(solution.plan, problem);
    EXPECT_TRUE(report.ok) << (report.failures.empty() ? "" : report.failures.front());
    EXPECT_NEAR(report.tissueDamage, solution.plan.tissueDamage, 1e-9);
}
