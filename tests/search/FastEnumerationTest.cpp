// SearchSettings::fastEnumeration (the default) against the plain enumeration of every chain:
// the same maps and the same plans, bit for bit, on Example 1 and on seeded random problems with
// and without obstacles and clinical limits, with constant and bounded curvature, in the
// paper's pattern and as a tree of arcs. Kept cheap: small grids except Example 1's own.
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/plan/RandomProblem.h"
#include "needleplan/search/AnalyticArcValidator.h"
#include "needleplan/search/MultiTargetSearch.h"
#include "needleplan/search/SearchSettingsFor.h"
#include "support/ChainBits.h"
#include "support/PlanChecks.h"
#include "support/SeededProblems.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

using namespace needleplan;
using testing_support::chainDifference;
using testing_support::examplePath;
using testing_support::sameBits;

namespace
{
    /** Runs the map of \e problem with \e settings plainly and fast and expects the same bits;
        returns the number of feasible ports. */
    std::size_t expectSameMaps(const Problem &problem, SearchSettings settings, const std::string &what)
    {
        SCOPED_TRACE(what);
        const AnalyticArcValidator validator(problem.ports.z, problem.tissue, problem.spheres, problem.radius);
        settings.fastEnumeration = false;
        const SearchResult plain =
            MultiTargetSearch(problem.radius, problem.targets, &validator, settings).run(problem.ports);
        settings.fastEnumeration = true;
        const MultiTargetSearch fastSearch(problem.radius, problem.targets, &validator, settings);
        const SearchResult fast = fastSearch.run(problem.ports);
        std::size_t feasible = 0;
        for (double damage : plain.maps.minimum)
            feasible += std::isfinite(damage) ? 1 : 0;
        EXPECT_EQ(plain.maps.perOrder.size(), fast.maps.perOrder.size());
        if (plain.maps.perOrder.size() != fast.maps.perOrder.size())
            return feasible;
        for (std::size_t o = 0; o < plain.maps.perOrder.size(); ++o)
            EXPECT_TRUE(sameBits(plain.maps.perOrder[o], fast.maps.perOrder[o])) << "order " << o;
        EXPECT_TRUE(sameBits(plain.maps.minimum, fast.maps.minimum));
        EXPECT_EQ(plain.maps.bestOrder, fast.maps.bestOrder);
        EXPECT_EQ(plain.bestPort, fast.bestPort);
        EXPECT_EQ(chainDifference(plain.best, fast.best), "");
        EXPECT_EQ(chainDifference(plain.bestPattern, fast.bestPattern), "");

        // One rotation alone (the refinement's objective) takes the path without cached cosines.
        if (!plain.best || settings.orderSearch != OrderSearch::Exhaustive)
            return feasible;
        settings.fastEnumeration = false;
        const MultiTargetSearch plainSearch(problem.radius, problem.targets, &validator, settings);
        for (double rotation : {plain.best->rotation, plain.best->rotation + 0.01})
            EXPECT_EQ(chainDifference(plainSearch.bestChainAt(plain.best->port, plain.best->order, rotation),
                                      fastSearch.bestChainAt(plain.best->port, plain.best->order, rotation)),
                      "");
        return feasible;
    }

    Problem smallRandomProblem(std::uint64_t seed, std::size_t targets, std::size_t spheres)
    {
        return randomProblem(testing_support::seededSpec(seed, targets, spheres, 5, 61));
    }

    /** Calls check(problem, settings, what) on 3 x 3 ports of the random problems of \e targets
        targets, seeds 1 and 2, with no and with four spheres, in the pattern and as a tree of
        arcs (the pattern's best chain asked for too). */
    template <class Check>
    void forSmallVariants(std::size_t targets, Check check)
    {
        for (std::uint64_t seed = 1; seed <= 2; ++seed)
            for (std::size_t spheres : {std::size_t(0), std::size_t(4)})
                for (bool tree : {false, true})
                {
                    Problem problem = smallRandomProblem(seed, targets, spheres);
                    problem.ports.nx = problem.ports.ny = 3;
                    SearchSettings settings = searchSettingsFor(problem, 2);
                    settings.treeOfArcs = tree;
                    settings.alsoPattern = tree;
                    check(problem, settings,
                          "seed " + std::to_string(seed) + ", " + std::to_string(spheres) + " spheres" +
                              (tree ? ", tree" : ", pattern"));
                }
    }
}  // namespace

TEST(FastEnumeration, ExampleOneMapsAreThePlainEnumerationsBitForBit)
{
    const Problem problem = readProblemFile(examplePath("paper_example1.json"));
    SearchSettings settings = searchSettingsFor(problem, 2);
    settings.alsoPattern = true;
    settings.treeOfArcs = false;
    expectSameMaps(problem, settings, "pattern");
    settings.treeOfArcs = true;
    expectSameMaps(problem, settings, "tree of arcs");
    // Every other port (the same ports, in a 21 x 21 grid) is enough for the pre-filter's role.
    Problem coarser = problem;
    coarser.ports.nx = coarser.ports.ny = 21;
    settings.reachabilityFilter = false;
    expectSameMaps(coarser, settings, "tree of arcs without the pre-filter");
}

TEST(FastEnumeration, ChainsBlockedWhereTheyWouldWinGiveThePlainEnumerationsNextBitForBit)
{
    // Spheres on Example 1's best chain (the middle of each of its arcs) block it and
    // its neighbours at many ports: the fast enumeration, which enumerates rotations by their
    // floors only until the first valid chain in rank order is certain, must then go on to
    // the very chain the plain enumeration takes.
    Problem problem = readProblemFile(examplePath("paper_example1.json"));
    problem.ports.nx = problem.ports.ny = 9;
    SearchSettings settings = searchSettingsFor(problem, 2);
    settings.alsoPattern = true;
    const AnalyticArcValidator free(problem.ports.z, problem.tissue, problem.spheres, problem.radius);
    const SearchResult unblocked =
        MultiTargetSearch(problem.radius, problem.targets, &free, settings).run(problem.ports);
    ASSERT_TRUE(unblocked.best);
    problem.spheres.clear();
    for (const ChainArc &piece : unblocked.best->arcs)
        problem.spheres.push_back({piece.arc.pointAt(0.5 * piece.arc.angle), 0.06});
    for (bool tree : {false, true})
    {
        settings.treeOfArcs = tree;
        expectSameMaps(problem, settings, tree ? "blocked, tree" : "blocked, pattern");
    }
    // The spheres do block the chains that would win: dearer plans at some ports, none at others.
    const AnalyticArcValidator blocked(problem.ports.z, problem.tissue, problem.spheres, problem.radius);
    const SearchResult detour =
        MultiTargetSearch(problem.radius, problem.targets, &blocked, settings).run(problem.ports);
    std::size_t dearer = 0;
    for (std::size_t p = 0; p < detour.maps.minimum.size(); ++p)
        dearer += std::isfinite(detour.maps.minimum[p]) && detour.maps.minimum[p] > unblocked.maps.minimum[p] ? 1 : 0;
    EXPECT_GT(dearer, 10u) << dearer;
}

TEST(FastEnumeration, ExampleOneBoundedCurvatureIsUntouched)
{
    Problem problem = readProblemFile(examplePath("paper_example1.json"));
    problem.ports.nx = problem.ports.ny = 9;
    problem.steering = Steering::BoundedCurvature;
    SearchSettings settings = searchSettingsFor(problem, 2);
    settings.alsoPattern = true;
    for (bool tree : {false, true})
    {
        settings.treeOfArcs = tree;
        expectSameMaps(problem, settings, tree ? "bounded, tree" : "bounded, pattern");
    }
}

TEST(FastEnumeration, RandomProblemsMapsAreThePlainEnumerationsBitForBit)
{
    for (std::uint64_t seed = 1; seed <= 4; ++seed)
        for (std::size_t spheres : {std::size_t(0), std::size_t(4)})
            for (std::size_t targets : {std::size_t(2), std::size_t(3), std::size_t(4)})
                for (Steering steering : {Steering::ConstantCurvature, Steering::BoundedCurvature})
                    for (bool tree : {false, true})
                    {
                        if (steering == Steering::BoundedCurvature && targets == 4)
                            continue;  // the bounded search does not change; keep the test cheap
                        Problem problem = smallRandomProblem(seed, targets, spheres);
                        problem.steering = steering;
                        SearchSettings settings = searchSettingsFor(problem, 2);
                        settings.treeOfArcs = tree;
                        settings.alsoPattern = tree;
                        expectSameMaps(problem, settings,
                                       "seed " + std::to_string(seed) + ", " + std::to_string(spheres) +
                                           " spheres, " + std::to_string(targets) + " targets, " +
                                           steeringName(steering) + (tree ? ", tree" : ", pattern"));
                    }
}

TEST(FastEnumeration, FiveTargetsMapsAreThePlainEnumerationsBitForBit)
{
    // The longest orders the rotations' floors are used on (ChainCostBound::kFlooredTargets).
    forSmallVariants(5, [](const Problem &problem, SearchSettings settings, const std::string &what) {
        settings.orderSearch = OrderSearch::Exhaustive;
        expectSameMaps(problem, settings, what);
    });
}

TEST(FastEnumeration, ClinicalLimitsAndOneTargetAreThePlainEnumerationsBitForBit)
{
    std::size_t feasible = 0, ports = 0;
    for (std::uint64_t seed = 5; seed <= 7; ++seed)
    {
        Problem problem = smallRandomProblem(seed, 3, 2);
        SearchSettings settings = searchSettingsFor(problem, 2);
        settings.limits.maxArcAngle = 1.4;
        settings.limits.maxZ = 1.95;
        settings.limits.maxLength = 3.2;
        settings.limits.maxSpins = 2;
        settings.limits.minEntryHeadingZ = 0.7;
        for (bool tree : {false, true})
        {
            settings.treeOfArcs = tree;
            feasible +=
                expectSameMaps(problem, settings, "limits, seed " + std::to_string(seed) + (tree ? ", tree" : ""));
            ports += problem.ports.size();
        }
        const Problem one = smallRandomProblem(seed, 1, 0);
        expectSameMaps(one, searchSettingsFor(one, 2), "one target, seed " + std::to_string(seed));
    }
    // The limits leave some plans and refuse others: both sides were compared.
    EXPECT_GT(feasible, 0u);
    EXPECT_LT(feasible, ports);
}

TEST(FastEnumeration, BeamAndBranchAndBoundGrowTheSameChainsBitForBit)
{
    // Both grow their chains by the streamlined kernels too (spins completed before a chain is
    // returned): the beam's and the exact search's plans and maps are the plain ones'.
    forSmallVariants(7, [](const Problem &problem, SearchSettings settings, const std::string &what) {
        settings.orderSearch = OrderSearch::Beam;
        settings.beamWidth = 64;
        expectSameMaps(problem, settings, "beam, " + what);
    });
    forSmallVariants(5, [](const Problem &problem, SearchSettings settings, const std::string &what) {
        settings.orderSearch = OrderSearch::BranchAndBound;
        expectSameMaps(problem, settings, "branch and bound, " + what);
    });
}
