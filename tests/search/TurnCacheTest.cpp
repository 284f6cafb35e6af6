// TurnCache, the turning points branch and bound keeps by arc and target while it grows a
// branch: an entry is found only for the node and target it was added for, only until the
// branch that added it is released, and a node at the same index afterwards starts empty; the
// children grown through it, and their bounds from the distances it keeps, are those grown
// without it, bit for bit; so are the children grown from the CS paths it keeps for each cut of
// an insertion with bounded curvature.
#include "CandidateTree.h"
#include "TurnCache.h"

#include "needleplan/geometry/Angles.h"
#include "needleplan/plan/RandomProblem.h"
#include "needleplan/search/SearchSettingsFor.h"
#include "support/SeededProblems.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

using namespace needleplan;
using namespace needleplan::detail;

namespace
{
    CircleRoots rootsAt(double rho)
    {
        CircleRoots roots;
        roots.rho = rho;
        return roots;
    }

    bool sameDouble(double a, double b)
    {
        return std::memcmp(&a, &b, sizeof a) == 0;
    }

    /** The two nodes are the same arc from the same turn, to the last bit. */
    std::string nodeDifference(const CandidateTree::Node &a, const CandidateTree::Node &b)
    {
        const double fieldsA[] = {a.arc.center.x(), a.arc.center.y(), a.arc.center.z(), a.arc.e1.x(), a.arc.e1.y(),
                                  a.arc.e1.z(), a.arc.e2.x(), a.arc.e2.y(), a.arc.e2.z(), a.arc.radius, a.arc.angle,
                                  a.turnParam, a.cost, a.straight, a.spin};
        const double fieldsB[] = {b.arc.center.x(), b.arc.center.y(), b.arc.center.z(), b.arc.e1.x(), b.arc.e1.y(),
                                  b.arc.e1.z(), b.arc.e2.x(), b.arc.e2.y(), b.arc.e2.z(), b.arc.radius, b.arc.angle,
                                  b.turnParam, b.cost, b.straight, b.spin};
        for (std::size_t i = 0; i < std::size(fieldsA); ++i)
            if (!sameDouble(fieldsA[i], fieldsB[i]))
                return "field " + std::to_string(i);
        if (a.target != b.target || a.parent != b.parent || a.branchFrom != b.branchFrom || a.spins != b.spins)
            return "links";
        return "";
    }

    /** Grows \e tree and \e plain side by side below \e node (the same node in both) depth
        first, as branch and bound does (the cache's branch released before the tree's), the
        first four children of each node only, and compares every child and its bound. */
    struct SideBySide
    {
        const ChainGrowth &growth;
        CandidateTree cached, plain;
        TurnCache cache;
        std::size_t children{0}, keptTurns{0}, metAgain{0};

        /** Bounded curvature: the cuts of the channel of \e node the cache holds paths to \e
            target for, before its children are grown. */
        std::size_t cutsKept(int node, int target)
        {
            std::size_t kept = 0;
            double upTo = cached.insertionOf(node).endParam();
            for (int on = node; on >= 0; upTo = cached[on].turnParam, on = cached[on].branchFrom)
                if (const ArcTurns *entry = cache.find(on, target))
                    kept += entry->cutAt(upTo) != nullptr ? 1 : 0;
            return kept;
        }

        void addChildren(int node, int target, std::vector<int> &addedCached, std::vector<int> &addedPlain,
                         std::vector<ArcTurns::Turn *> &turns)
        {
            if (!growth.bounded())
            {
                growth.addChildrenFast(cached, node, target, addedCached, nullptr, 0, &cache, &turns);
                growth.addChildrenFast(plain, node, target, addedPlain);
                return;
            }
            metAgain += cutsKept(node, target);
            growth.addChildren(cached, node, target, addedCached, std::numeric_limits<double>::infinity(), &cache);
            growth.addChildren(plain, node, target, addedPlain);
            turns.resize(addedCached.size(), nullptr);
        }

        void grow(int node, std::size_t depth)
        {
            const std::size_t n = growth.targets().size();
            if (depth + 1 == n)
                return;
            const std::size_t mark = cached.nodes.size();
            const std::size_t cacheMark = cache.mark();
            std::vector<int> addedCached, addedPlain;
            std::vector<ArcTurns::Turn *> turns;
            for (int target = 0; target < int(n); ++target)
                    if ((cached.reachedMask(node) & (1u << unsigned(target))) == 0)
                    addChildren(node, target, addedCached, addedPlain, turns);
            ASSERT_EQ(addedCached, addedPlain);
            ASSERT_EQ(turns.size(), addedCached.size());
            for (std::size_t i = 0; i < addedCached.size(); ++i)
            {
                const int child = addedCached[i];
                ASSERT_EQ(nodeDifference(cached[child], plain[child]), "") << "node " << child;
                const double expected = growth.remainingBound(plain, child);
                ++children;
                if (turns[i] == nullptr)
                    continue;
                ++keptTurns;
                metAgain += turns[i]->distancesKnown != 0 ? 1 : 0;  // another chain's, kept
                EXPECT_TRUE(sameDouble(growth.remainingBound(cached, child, *turns[i]), expected)) << "node " << child;
                EXPECT_TRUE(sameDouble(growth.remainingBound(cached, child, *turns[i]), expected)) << "again";
            }
            for (std::size_t i = 0; i < addedCached.size() && i < 4; ++i)
                grow(addedCached[i], depth + 1);
            cache.release(cacheMark);
            cached.nodes.resize(mark);
            plain.nodes.resize(mark);
        }
    };
}  // namespace

TEST(TurnCache, EntriesBelongToTheirNodeAndTargetUntilTheirBranchIsReleased)
{
    TurnCache cache(3);
    EXPECT_EQ(cache.find(0, 0), nullptr);
    cache.add(4, 1, rootsAt(4.1));
    const std::size_t branch = cache.mark();
    cache.add(7, 2, rootsAt(7.2));
    cache.add(4, 2, rootsAt(4.2));  // a node that entered before the branch
    ASSERT_NE(cache.find(7, 2), nullptr);
    EXPECT_EQ(cache.find(7, 2)->roots.rho, 7.2);
    EXPECT_EQ(cache.find(4, 2)->roots.rho, 4.2);
    EXPECT_EQ(cache.find(7, 1), nullptr);
    EXPECT_EQ(cache.find(5, 2), nullptr);

    cache.release(branch);
    EXPECT_EQ(cache.find(7, 2), nullptr);
    ASSERT_NE(cache.find(4, 1), nullptr);
    EXPECT_EQ(cache.find(4, 1)->roots.rho, 4.1);
    EXPECT_EQ(cache.find(4, 2)->roots.rho, 4.2);

    // Another node at index 7: nothing of the first one's is left.
    cache.find(4, 1)->room(0.25);
    ArcTurns &fresh = cache.add(7, 0, rootsAt(7.0));
    EXPECT_EQ(fresh.known, 0u);
    EXPECT_EQ(cache.find(7, 2), nullptr);
    cache.reset(3);
    EXPECT_EQ(cache.find(4, 1), nullptr);
}

TEST(TurnCache, TurnsAreKeptByTheBitsOfTheirParameter)
{
    ArcTurns turns;
    EXPECT_EQ(turns.at(0.5), nullptr);
    ArcTurns::Turn *first = turns.room(0.5);
    ASSERT_NE(first, nullptr);
    first->found = true;
    ASSERT_NE(turns.at(0.5), nullptr);
    EXPECT_TRUE(turns.at(0.5)->found);
    EXPECT_EQ(turns.at(std::nextafter(0.5, 1.0)), nullptr);
    ASSERT_NE(turns.room(0.0), nullptr);
    EXPECT_EQ(turns.at(-0.0), nullptr);  // -0 and 0 give different bits downstream
    EXPECT_NE(turns.at(0.0), nullptr);
    EXPECT_EQ(turns.room(1.0), nullptr);  // two at most
}

TEST(TurnCache, BoundedCutsAreKeptByTheBitsOfTheirCutTheLatestFourOnlyAndNoneInANewEntry)
{
    TurnCache cache(3);
    const std::size_t before = cache.mark();
    ArcTurns &entry = cache.addBounded(4, 1);
    EXPECT_EQ(entry.cutAt(0.5), nullptr);
    entry.newCut(0.5).paths.emplace_back(0.25, CsPath{});
    ASSERT_NE(entry.cutAt(0.5), nullptr);
    EXPECT_EQ(entry.cutAt(0.5)->paths.size(), 1u);
    EXPECT_EQ(entry.cutAt(std::nextafter(0.5, 1.0)), nullptr);
    for (double upTo : {1.0, 1.5, 2.0, 2.5})
        entry.newCut(upTo);
    EXPECT_EQ(entry.cutAt(0.5), nullptr);  // the oldest gave way
    ASSERT_NE(entry.cutAt(1.0), nullptr);
    EXPECT_TRUE(entry.cutAt(1.0)->paths.empty());
    ASSERT_NE(entry.cutAt(2.5), nullptr);
    cache.release(before);
    EXPECT_EQ(cache.find(4, 1), nullptr);
    const ArcTurns &again = cache.addBounded(4, 1);  // the same slot, for a new node 4
    EXPECT_EQ(again.cutAt(1.0), nullptr);
    EXPECT_EQ(again.cutAt(2.5), nullptr);
}

TEST(TurnCache, ChildrenAndBoundsGrownThroughItAreThePlainOnesBitForBit)
{
    // Seeded random problems of six targets, as a tree of arcs and in the paper's pattern: every
    // child added with the cache is the one added without it, and its bound from the distances
    // kept on its turn is remainingBound()'s own, the first time and when kept.
    std::size_t children = 0, metAgain[2] = {0, 0};
    for (std::uint64_t seed = 1; seed <= 2; ++seed)
        for (bool treeOfArcs : {true, false})
        {
            SCOPED_TRACE("seed " + std::to_string(seed) + (treeOfArcs ? ", tree" : ", pattern"));
            const Problem problem = randomProblem(testing_support::seededSpec(seed, 6, 0, 3, 16));
            SearchSettings settings = searchSettingsFor(problem, 1);
            settings.treeOfArcs = treeOfArcs;
            const ChainGrowth growth(problem.radius, problem.targets, nullptr, settings);
            ASSERT_TRUE(growth.hasFastEnumeration());
            SideBySide grown{growth, {}, {}, TurnCache(problem.targets.size())};
            std::vector<double> rotations;
            for (int k = 0; k < 32; ++k)
                rotations.push_back(2.0 * kPi * k / 32.0);
            std::vector<int> roots;
            const Eigen::Vector3d port(0.5, 0.5, 0.0);
            growth.addRoots(grown.cached, port, 0, 1, rotations, roots);
            std::vector<int> plainRoots;
            growth.addRoots(grown.plain, port, 0, 1, rotations, plainRoots);
            ASSERT_EQ(roots, plainRoots);
            ASSERT_FALSE(roots.empty());
            for (int root : roots)
                grown.grow(root, 0);
            children += grown.children;
            metAgain[treeOfArcs ? 1 : 0] += grown.metAgain;
        }
    EXPECT_GT(children, 2000u);
    EXPECT_GT(metAgain[1], 500u);  // the tree's chains take turns their cousins took
    EXPECT_EQ(metAgain[0], 0u);    // the pattern's never retract past their last arc
}

TEST(TurnCache, BoundedPathsKeptForACutAreTheOnesFoundAgainBitForBit)
{
    // With bounded curvature the cache keeps each cut's CS paths: every child grown through it,
    // as a tree of arcs, is the one grown without it, and the chains below take cuts kept.
    std::size_t children = 0, metAgain = 0;
    for (std::uint64_t seed = 1; seed <= 3; ++seed)
    {
        SCOPED_TRACE("seed " + std::to_string(seed));
        Problem problem = randomProblem(testing_support::seededSpec(seed, 6, 0, 3, 16));
        problem.steering = Steering::BoundedCurvature;
        const SearchSettings settings = searchSettingsFor(problem, 1);
        ASSERT_TRUE(settings.treeOfArcs);
        const ChainGrowth growth(problem.radius, problem.targets, nullptr, settings);
        ASSERT_TRUE(growth.bounded());
        SideBySide grown{growth, {}, {}, TurnCache(problem.targets.size())};
        for (const Eigen::Vector3d &port : {Eigen::Vector3d(0.5, 0.5, 0.0), Eigen::Vector3d(0.2, 0.7, 0.0)})
            for (int first = 0; first < 3; ++first)
            {
                std::vector<int> roots, plainRoots;
                growth.addRoots(grown.cached, port, first, first + 1, {0.0}, roots);
                growth.addRoots(grown.plain, port, first, first + 1, {0.0}, plainRoots);
                ASSERT_EQ(roots, plainRoots);
                for (int root : roots)
                    grown.grow(root, 0);
            }
        children += grown.children;
        metAgain += grown.metAgain;
    }
    EXPECT_GT(children, 5000u);
    EXPECT_GT(metAgain, 3000u);  // cuts taken again by the chains below
}
