// The floors on the chains of one first arc (src/search/ChainCostBound.h), against the chains the
// plain enumeration builds at that rotation: never above the best, and sharp.

#include "ChainCostBound.h"

#include "needleplan/geometry/Angles.h"
#include "needleplan/geometry/FirstArcFamily.h"
#include "needleplan/plan/RandomProblem.h"
#include "needleplan/search/MultiTargetSearch.h"
#include "needleplan/search/SearchSettingsFor.h"
#include "support/SeededProblems.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

using namespace needleplan;

namespace
{
    constexpr double kInfinity = std::numeric_limits<double>::infinity();
    constexpr detail::ChainCostFloor kNoCutoff{kInfinity, kInfinity};

    /** The floor of the first arc at \e rotation from \e port, as FixedOrderEnumeration asks it. */
    detail::ChainCostFloor floorAt(const detail::ChainCostBound &bound, double radius,
                                   const std::vector<Eigen::Vector3d> &targets, const Eigen::Vector3d &port,
                                   const std::vector<int> &order, double rotation,
                                   const detail::ChainCostFloor &cutoff = kNoCutoff)
    {
        const FirstArcFamily family(port, targets[std::size_t(order[0])], radius, targets[std::size_t(order[1])]);
        if (!family.exists())
            return kNoCutoff;
        const Arc arc = family.arcAt(std::cos(rotation), std::sin(rotation));
        return bound.floorFrom(arc, std::cos(family.arcAngle()), std::sin(family.arcAngle()), order, cutoff);
    }

    /** The least damage of the plain enumeration at one rotation, without obstacles. */
    double bestAt(double radius, const std::vector<Eigen::Vector3d> &targets, bool tree, const Eigen::Vector3d &port,
                  const std::vector<int> &order, double rotation)
    {
        SearchSettings settings;
        settings.treeOfArcs = tree;
        settings.fastEnumeration = false;
        const MultiTargetSearch search(radius, targets, nullptr, settings);
        const std::optional<InsertionChain> chain = search.bestChainAt(port, order, rotation);
        return chain ? chain->damage() : kInfinity;
    }

    struct Tally
    {
        std::size_t chains{0}, sharpChecked{0}, sharp{0}, ruledOut{0}, empty{0};
    };

    /** Every order and rotation of \e problem's ports: the floors (and, cut off just above the
        best, the floors with a cut-off) are never above the best chain; tallied, how often they
        are within 1e-5 of it (on orders it is sharp on) and how often a rotation without chains
        is ruled out. */
    Tally checkProblem(const Problem &problem, unsigned rotations, const std::string &what, int orderStride = 1)
    {
        SCOPED_TRACE(what);
        Tally tally;
        std::vector<int> order(problem.targets.size());
        std::iota(order.begin(), order.end(), 0);
        const detail::ChainCostBound treeBound(problem.radius, problem.targets, true);
        const detail::ChainCostBound patternBound(problem.radius, problem.targets, false);
        int permutation = 0;
        do
            for (std::size_t p = 0; p < problem.ports.size() && permutation % orderStride == 0; ++p)
                for (unsigned k = 0; k < rotations; ++k)
                {
                    const Eigen::Vector3d port = problem.ports.port(p);
                    const double alpha = rotationSample(k, rotations);
                    const double tree = bestAt(problem.radius, problem.targets, true, port, order, alpha);
                    const double pattern = bestAt(problem.radius, problem.targets, false, port, order, alpha);
                    const detail::ChainCostFloor floor =
                        floorAt(treeBound, problem.radius, problem.targets, port, order, alpha);
                    const detail::ChainCostFloor patternFloor =
                        floorAt(patternBound, problem.radius, problem.targets, port, order, alpha);
                    EXPECT_FALSE(std::isnan(floor.any) || std::isnan(floor.pattern) || std::isnan(patternFloor.any));
                    EXPECT_LE(floor.any, tree) << "port " << p << " rotation " << k;
                    EXPECT_LE(floor.pattern, pattern) << "port " << p << " rotation " << k;
                    EXPECT_LE(patternFloor.any, pattern) << "port " << p << " rotation " << k;
                    EXPECT_LE(floor.any, floor.pattern);
                    if (tree == kInfinity)
                    {
                        ++tally.empty;
                        tally.ruledOut += floor.any == kInfinity ? 1 : 0;
                        continue;
                    }
                    ++tally.chains;
                    if (order.size() <= detail::ChainCostBound::kSharpTargets)
                    {
                        ++tally.sharpChecked;
                        tally.sharp += floor.any >= tree * (1.0 - 1e-5) ? 1 : 0;
                    }
                    // With a cut-off a little above the best, the floor stays at or below it
                    // and at or above the least of the cut-off and the floor without one.
                    const double cut = tree * (1.0 + 1e-3);
                    const detail::ChainCostFloor cutFloor =
                        floorAt(treeBound, problem.radius, problem.targets, port, order, alpha, {cut, cut});
                    EXPECT_LE(cutFloor.any, tree);
                    EXPECT_GE(cutFloor.any, std::min(cut, floor.any));
                }
        while (++permutation, std::next_permutation(order.begin(), order.end()));
        return tally;
    }
}  // namespace

TEST(ChainCostBound, NeverAboveTheBestChainOfItsRotationAndSharpBelowIt)
{
    Tally total;
    for (std::uint64_t seed = 1; seed <= 3; ++seed)
        for (std::size_t targets : {std::size_t(2), std::size_t(3), std::size_t(4)})
        {
            const unsigned rotations = targets == 4 ? 13 : 31;
            const Problem problem = randomProblem(testing_support::seededSpec(seed, targets, 0, 3, rotations));
            const Tally tally =
                checkProblem(problem, rotations, "seed " + std::to_string(seed) + ", " + std::to_string(targets));
            total.chains += tally.chains;
            total.sharpChecked += tally.sharpChecked;
            total.sharp += tally.sharp;
            total.empty += tally.empty;
            total.ruledOut += tally.ruledOut;
        }
    // Sharp: a floor of 0 everywhere would pass the checks above, not this.
    ASSERT_GT(total.sharpChecked, 1000u);
    EXPECT_GT(double(total.sharp), 0.95 * double(total.sharpChecked));
    EXPECT_GT(double(total.ruledOut), 0.5 * double(total.empty));
}

TEST(ChainCostBound, NeverAboveTheBestChainForTighterAndLooserNeedles)
{
    // A tighter needle turns its arcs towards half circles and its targets towards double
    // roots; a looser one leaves many first arcs without a turning point.
    for (double radius : {0.8, 1.0, 3.0})
    {
        std::size_t chains = 0;
        for (std::uint64_t seed = 11; seed <= 12; ++seed)
        {
            RandomProblemSpec spec = testing_support::seededSpec(seed, 3, 0, 3, 31);
            spec.radius = radius;
            chains += checkProblem(randomProblem(spec), 31, "R " + std::to_string(radius) + ", seed " +
                                                                std::to_string(seed))
                          .chains;
        }
        EXPECT_GT(chains, 100u) << "R " << radius;
    }
}

TEST(ChainCostBound, NeverAboveTheBestChainOnFiveTargets)
{
    // The longest orders floored (kFlooredTargets): looser there, never above.
    const Problem problem = randomProblem(testing_support::seededSpec(4, 5, 0, 3, 13));
    const Tally tally = checkProblem(problem, 13, "five targets", 5);
    EXPECT_GT(tally.chains, 100u) << tally.chains << " of " << tally.chains + tally.empty;
}

TEST(ChainCostBound, ExampleOneAtTheSamePortsAsTheMap)
{
    Problem problem;
    problem.radius = 1.5;
    problem.targets = {{0.3, 0.65, 1.5}, {0.4, 0.3, 1.4}, {0.1, 0.5, 1.6}};
    problem.ports = PortGrid{0.0, 1.0, 0.0, 1.0, 0.0, 6, 6};
    const Tally tally = checkProblem(problem, 45, "Example 1");
    EXPECT_GT(double(tally.sharp), 0.95 * double(tally.sharpChecked));
}

TEST(ChainCostBound, DegenerateTargetsGetAFloorNoHigherThanTheirChains)
{
    // Targets where the closed form degenerates: on the first arc's axis (every point of its
    // circle equidistant), at distance R from its centre (K = 2 R^2), on the arc itself, at the
    // port, doubled, and the first arc a half circle (d = 2R).
    const double r = 1.0;
    const Eigen::Vector3d port(0.0, 0.0, 0.0);
    const Eigen::Vector3d first(0.0, 0.0, 1.5);
    const FirstArcFamily family(port, first, r, Eigen::Vector3d(1.0, 0.0, 1.0));
    const Arc arc = family.arcAt(0.0);
    const Eigen::Vector3d normal = arc.e1.cross(arc.e2);
    const std::vector<Eigen::Vector3d> seconds = {arc.center + 0.5 * normal,
                                                  arc.center + r * normal,
                                                  arc.center + 2.0 * r * normal,
                                                  arc.pointAt(0.3 * arc.angle),
                                                  arc.pointAt(arc.angle),
                                                  port + Eigen::Vector3d(0.0, 0.0, 1e-9),
                                                  first,
                                                  arc.center + r * (arc.e1 + normal).normalized(),
                                                  arc.center};
    for (std::size_t i = 0; i < seconds.size(); ++i)
        for (bool tree : {false, true})
            for (double alpha : {0.0, 0.7, kPi})
            {
                SCOPED_TRACE("second target " + std::to_string(i) + (tree ? ", tree" : ", pattern"));
                std::vector<Eigen::Vector3d> targets = {first, seconds[i], Eigen::Vector3d(0.2, 0.1, 1.2)};
                const detail::ChainCostBound bound(r, targets, tree);
                for (const std::vector<int> &order : {std::vector<int>{0, 1}, std::vector<int>{0, 1, 2}})
                {
                    const std::vector<Eigen::Vector3d> used(targets.begin(),
                                                            targets.begin() + std::ptrdiff_t(order.size()));
                    const detail::ChainCostFloor floor = floorAt(bound, r, targets, port, order, alpha);
                    ASSERT_FALSE(std::isnan(floor.any) || std::isnan(floor.pattern));
                    EXPECT_GE(floor.any, 0.0);
                    EXPECT_LE(floor.any, bestAt(r, used, tree, port, order, alpha));
                }
            }
    // The half circle: the port and the first target 2R apart.
    const std::vector<Eigen::Vector3d> targets = {Eigen::Vector3d(0.0, 0.0, 2.0 * r), Eigen::Vector3d(0.5, 0.2, 1.0),
                                                  Eigen::Vector3d(-0.4, 0.1, 1.4)};
    for (bool tree : {false, true})
    {
        const detail::ChainCostBound bound(r, targets, tree);
        for (double alpha : {0.0, 1.0, 2.5})
        {
            const detail::ChainCostFloor floor = floorAt(bound, r, targets, port, {0, 1, 2}, alpha);
            EXPECT_LE(floor.any, bestAt(r, targets, tree, port, {0, 1, 2}, alpha));
        }
    }
}
