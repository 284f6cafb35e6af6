// The exhaustive search grows its chains depth first and checks a chain only when it beats the
// best valid one so far. Its answer must be, bit for bit, the ranking's: every chain of the port
// and order enumerated, stably sorted by damage, the first valid one (and the first valid chain
// of the paper's pattern) taken. The ranking is rebuilt here from the growth rules.
#include "CandidateTree.h"

#include "needleplan/geometry/Angles.h"
#include "needleplan/plan/RandomProblem.h"
#include "needleplan/search/AnalyticArcValidator.h"
#include "needleplan/search/MultiTargetSearch.h"
#include "needleplan/search/SearchSettingsFor.h"
#include "support/ChainBits.h"

#include <gtest/gtest.h>

#include <algorithm>

using namespace needleplan;
using testing_support::chainDifference;

namespace
{
    /** What the ranking found for one port and order, and what it met on the way. */
    struct Ranked
    {
        BestChains chains;
        bool cheapestBlocked{false};  // the cheapest chain was not valid
        bool tied{false};             // another chain costs exactly what the answer does
    };

    void growAll(detail::CandidateTree &tree, const detail::ChainGrowth &growth, int node,
                 const std::vector<int> &order, std::size_t depth, std::vector<int> &leaves)
    {
        if (depth + 1 == order.size())
        {
            leaves.push_back(node);
            return;
        }
        std::vector<int> children;
        growth.addChildren(tree, node, order[depth + 1], children);
        for (int child : children)
            growAll(tree, growth, child, order, depth + 1, leaves);
    }

    Ranked rankAll(const detail::ChainGrowth &growth, const Eigen::Vector3d &port, const std::vector<int> &order,
                   const std::vector<double> &rotations)
    {
        detail::CandidateTree tree;
        std::vector<int> roots, leaves;
        growth.addRoots(tree, port, order[0], order.size() > 1 ? order[1] : -1, rotations, roots);
        for (int root : roots)
            growAll(tree, growth, root, order, 0, leaves);
        std::stable_sort(leaves.begin(), leaves.end(), [&](int a, int b) { return tree[a].cost < tree[b].cost; });
        Ranked ranked;
        for (std::size_t i = 0; i < leaves.size(); ++i)
        {
            const int leaf = leaves[i];
            const bool wanted = !ranked.chains.best || (!ranked.chains.pattern && tree[leaf].pattern);
            if (!wanted || !growth.withinSpinLimit(tree, leaf))
                continue;
            if (!growth.isChainValid(tree, leaf))
            {
                ranked.cheapestBlocked = ranked.cheapestBlocked || i == 0;
                continue;
            }
            growth.completeSpins(tree, leaf);
            if (!ranked.chains.best)
            {
                ranked.chains.best = tree.chainOf(leaf, port);
                ranked.tied = i + 1 < leaves.size() && tree[leaves[i + 1]].cost == tree[leaf].cost;
            }
            if (tree[leaf].pattern && !ranked.chains.pattern)
                ranked.chains.pattern = tree.chainOf(leaf, port);
            if (ranked.chains.pattern)
                break;
        }
        return ranked;
    }
}  // namespace

TEST(ExhaustiveSearch, DepthFirstGivesTheRankingsFirstValidChains)
{
    // Spheres block some of the cheapest chains, and some chains tie for the least damage to
    // the last bit (the tie rule: the first enumerated); intermediate turns and the plain
    // enumeration (fastEnumeration off) both go through the depth-first search.
    std::size_t compared = 0, blocked = 0, tied = 0;
    for (const std::uint64_t seed : {1, 2, 3, 4})
        for (const unsigned turns : {0u, 1u})
            for (const bool tree : {true, false})
            {
                RandomProblemSpec spec;
                spec.targets = 3;
                spec.spheres = 3;
                spec.seed = seed;
                spec.rotationSamples = turns > 0 ? 8 : 24;
                spec.ports = PortGrid{0.0, 1.0, 0.0, 1.0, 0.0, 3, 3};
                Problem problem = randomProblem(spec);
                problem.treeOfArcs = tree;
                problem.orderSearch = OrderSearch::Exhaustive;
                problem.intermediateTurns = turns;
                problem.intermediateGrid = 3;
                problem.intermediateRotations = 4;
                const AnalyticArcValidator validator(problem.ports.z, problem.tissue, problem.spheres,
                                                     problem.radius);
                SearchSettings settings = settingsFor(problem, 1);
                settings.fastEnumeration = false;
                settings.alsoPattern = true;
                const MultiTargetSearch search(problem.radius, problem.targets, &validator, settings);
                const detail::ChainGrowth growth(problem.radius, problem.targets, &validator, settings);
                std::vector<double> rotations;
                for (unsigned k = 0; k < settings.rotationSamples; ++k)
                    rotations.push_back(rotationSample(k, settings.rotationSamples));
                for (std::size_t p = 0; p < problem.ports.size(); ++p)
                    for (const std::vector<int> &order : search.orders())
                    {
                        const Eigen::Vector3d port = problem.ports.port(p);
                        const BestChains got = search.bestChains(port, order);
                        const Ranked expected = rankAll(growth, port, order, rotations);
                        const std::string where = "seed " + std::to_string(seed) + ", turns " +
                                                  std::to_string(turns) + ", tree " + std::to_string(tree) +
                                                  ", port " + std::to_string(p);
                        EXPECT_EQ(chainDifference(got.best, expected.chains.best), "") << where;
                        EXPECT_EQ(chainDifference(got.pattern, expected.chains.pattern), "") << where;
                        ++compared;
                        blocked += expected.cheapestBlocked ? 1 : 0;
                        tied += expected.tied ? 1 : 0;
                    }
            }
    EXPECT_EQ(compared, 4u * 2u * 2u * 9u * 6u);
    EXPECT_GT(blocked, 0u);  // validity decided some answers
    EXPECT_GT(tied, 0u);     // and ties others
}
