// The certificate (ContinuousBound.h): on small boxes of ports all over the rectangle, never above
// a plan found there; closed-form for one target.
#include "needleplan/plan/RandomProblem.h"
#include "needleplan/search/ContinuousBound.h"
#include "needleplan/search/MultiTargetSearch.h"
#include "needleplan/search/SearchSettingsFor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace needleplan;

namespace
{
    constexpr double kInfinity = std::numeric_limits<double>::infinity();
}

TEST(ContinuousBound, NeverAboveAPlanFromAnySmallBoxOfPorts)
{
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int compared = 0;
    for (std::uint64_t seed = 201; seed <= 204; ++seed)
    {
        RandomProblemSpec spec;
        spec.seed = seed;
        spec.targets = 2 + seed % 3;
        spec.rotationSamples = 24;
        const Problem problem = randomProblem(spec);
        // No obstacles: the bound ignores them, so plans without them are the harder test.
        const MultiTargetSearch search(problem.radius, problem.targets, nullptr, searchSettingsFor(problem, 1));
        for (int box = 0; box < 12; ++box)
        {
            const double side = 0.04;
            const double x0 = unit(random) * (1.0 - side), y0 = unit(random) * (1.0 - side);
            const PortGrid ports{x0, x0 + side, y0, y0 + side, 0.0, 3, 3};
            const ContinuousBound bound = continuousLowerBound(problem.radius, problem.targets, ports, kInfinity,
                                                               ContinuousBoundSettings{200, 1e-9});
            EXPECT_FALSE(bound.closed);
            for (std::size_t p = 0; p < ports.size(); ++p)
                for (const std::vector<int> &order : search.orders())
                    if (const auto chain = search.bestChain(ports.port(p), order))
                    {
                        ++compared;
                        EXPECT_LE(bound.lowerBound, chain->damage()) << "seed " << seed << " box " << box;
                    }
        }
    }
    EXPECT_GE(compared, 100);
}

TEST(ContinuousBound, OneTargetIsTheFirstArcFromTheNearestPort)
{
    // One target: the damage is the first arc, 2 R asin(d / 2R), least from the nearest port.
    const double radius = 1.5;
    const std::vector<Eigen::Vector3d> targets{{0.3, 0.7, 1.4}};
    const PortGrid ports{0.5, 1.0, 0.0, 0.5, 0.0, 11, 11};
    const double nearest = std::hypot(0.2, 0.2, 1.4);
    const double exact = 2.0 * radius * std::asin(nearest / (2.0 * radius));
    const ContinuousBound bound =
        continuousLowerBound(radius, targets, ports, kInfinity, ContinuousBoundSettings{2000, 1e-9});
    EXPECT_LE(bound.lowerBound, exact);
    EXPECT_GT(bound.lowerBound, exact * (1.0 - 1e-6));
    // Given the optimum as the incumbent, it is proven optimal.
    const ContinuousBound closed =
        continuousLowerBound(radius, targets, ports, exact, ContinuousBoundSettings{2000, 1e-9});
    EXPECT_TRUE(closed.closed);
    EXPECT_LE(closed.lowerBound, exact);
    EXPECT_GE(closed.lowerBound, exact * (1.0 - 2e-9));  // to the relative gap, and round-off
}

TEST(ContinuousBound, BadInputIsRefused)
{
    const PortGrid ports{0.0, 1.0, 0.0, 1.0, 0.0, 2, 2};
    EXPECT_THROW(continuousLowerBound(0.0, {{0.5, 0.5, 1.0}}, ports, 1.0), std::invalid_argument);
    EXPECT_THROW(continuousLowerBound(1.5, {}, ports, 1.0), std::invalid_argument);
}
