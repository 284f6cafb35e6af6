// The search-internal BranchAndBound: each solve() is a new search (an earlier call's answer
// must not be returned for another order), among chains of equal damage the answer is the
// beam's, exactly as a search started from the beam's chain gives it, and merging chains by
// state changes no answer.
#include "OrderSearch.h"

#include "needleplan/geometry/Angles.h"
#include "needleplan/plan/RandomProblem.h"
#include "needleplan/search/AnalyticArcValidator.h"
#include "needleplan/search/MultiTargetSearch.h"
#include "needleplan/search/SearchSettingsFor.h"
#include "support/ChainBits.h"
#include "support/PlanChecks.h"
#include "support/SeededProblems.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>

using namespace needleplan;
using testing_support::chainDifference;

namespace
{
    std::vector<double> rotationsOf(unsigned count)
    {
        std::vector<double> rotations;
        for (unsigned k = 0; k < count; ++k)
            rotations.push_back(rotationSample(k, count));
        return rotations;
    }

    /** Targets in mirror pairs about the plane x = 0 and ports on it: mirrored chains cost the
        same to the last bit where the closed forms are symmetric, so the least damage ties. */
    Problem mirroredProblem(std::size_t pairs, std::uint64_t seed)
    {
        RandomProblemSpec spec;
        spec.targets = pairs;
        spec.seed = seed;
        spec.tissue = AlignedBox{{-1.0, 0.0, 0.0}, {1.0, 1.0, 2.0}};
        spec.targetRegion = AlignedBox{{0.05, 0.1, 1.2}, {0.5, 0.9, 1.8}};
        spec.ports = PortGrid{0.0, 0.0, 0.0, 1.0, 0.0, 1, 5};
        spec.rotationSamples = 24;
        Problem problem = randomProblem(spec);
        for (std::size_t t = 0; t < pairs; ++t)
            problem.targets.push_back({-problem.targets[t].x(), problem.targets[t].y(), problem.targets[t].z()});
        return problem;
    }
}  // namespace

TEST(BranchAndBound, EachSolveIsANewSearch)
{
    RandomProblemSpec spec;
    spec.targets = 3;
    spec.seed = 5;
    const Problem problem = randomProblem(spec);
    SearchSettings settings;
    settings.treeOfArcs = true;
    std::vector<double> rotations;
    for (unsigned k = 0; k < 24; ++k)
        rotations.push_back(rotationSample(k, 24));
    const detail::ChainGrowth growth(problem.radius, problem.targets, nullptr, settings);
    const Eigen::Vector3d port(0.5, 0.5, 0.0);

    // Two orders with plans of different damage, each found by a search of its own.
    std::vector<std::vector<int>> orders{{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    std::vector<std::pair<std::vector<int>, double>> feasible;
    for (const std::vector<int> &order : orders)
    {
        detail::BranchAndBound fresh(growth, port, rotations);
        if (const std::optional<InsertionChain> best = fresh.solve(&order).best)
            feasible.emplace_back(order, best->damage());
    }
    ASSERT_GE(feasible.size(), 2u);
    std::sort(feasible.begin(), feasible.end(), [](const auto &a, const auto &b) { return a.second < b.second; });
    const auto &[cheap, cheapDamage] = feasible.front();
    const auto &[dear, dearDamage] = feasible.back();
    ASSERT_LT(cheapDamage, dearDamage);

    // One search object, the cheaper order first: the second call must answer for its own order.
    detail::BranchAndBound reused(growth, port, rotations);
    ASSERT_TRUE(reused.solve(&cheap).best.has_value());
    const BestChains second = reused.solve(&dear);
    ASSERT_TRUE(second.best.has_value());
    EXPECT_EQ(second.best->order, dear);
    EXPECT_EQ(second.best->damage(), dearDamage);
}

TEST(BranchAndBound, AmongChainsOfEqualDamageTheBeamsIsTheAnswer)
{
    // The search does not start from the beam's chain (it would not pay), so where chains tie
    // for the least damage it asks the beam: the answer must be, bit for bit, what a search
    // started from the beam's chain gives, which keeps the beam's chain among equals.
    std::size_t tied = 0, beamsDiffer = 0;
    // Seeds 8, 10 and 16 have ports where the first chain of least damage branch and bound
    // meets is not the beam's.
    for (const std::uint64_t seed : {1, 2, 8, 10, 16})
        for (const bool tree : {true, false})
        {
            Problem problem = mirroredProblem(1 + seed % 3, seed);
            problem.treeOfArcs = tree;
            problem.orderSearch = OrderSearch::BranchAndBound;
            const AnalyticArcValidator validator(problem.ports.z, problem.tissue, problem.spheres, problem.radius);
            SearchSettings settings = settingsFor(problem, 1);
            settings.alsoPattern = true;
            const MultiTargetSearch search(problem.radius, problem.targets, &validator, settings);
            const detail::ChainGrowth growth(problem.radius, problem.targets, &validator, settings);
            const std::vector<double> rotations = rotationsOf(settings.rotationSamples);
            for (std::size_t p = 0; p < problem.ports.size(); ++p)
            {
                const Eigen::Vector3d port = problem.ports.port(p);
                const BestChains got = search.bestChainsOverOrders(port);
                const std::optional<InsertionChain> beam =
                    detail::beamSearch(growth, port, rotations, settings.beamWidth);
                detail::BranchAndBound seeded(growth, port, rotations);
                seeded.setIncumbent(beam);
                const BestChains expected = seeded.solve();
                EXPECT_EQ(chainDifference(got.best, expected.best), "") << "seed " << seed << ", port " << p;
                EXPECT_EQ(chainDifference(got.pattern, expected.pattern), "") << "seed " << seed << ", port " << p;
                detail::BranchAndBound fresh(growth, port, rotations);
                const BestChains first = fresh.solve();
                tied += fresh.tiedBest() || fresh.tiedPattern() ? 1 : 0;
                beamsDiffer += chainDifference(first.best, expected.best).empty() &&
                               chainDifference(first.pattern, expected.pattern).empty() ? 0 : 1;
            }
        }
    EXPECT_GT(tied, 0u);
    EXPECT_GT(beamsDiffer, 0u);
}

TEST(BranchAndBound, AStoppedSearchAnswersAtLeastAsWellAsTheQuickBeam)
{
    // Stopped early (OMPL's time limit), a port still gets a plan no worse than the narrow beam
    // a stopped port falls back on, even where branch and bound had found a plan of its own.
    std::size_t worseBefore = 0, ports = 0;
    for (const std::uint64_t seed : {3, 4, 5})
    {
        Problem problem = randomProblem(testing_support::seededSpec(seed, 6, 0, 2, 24));
        problem.orderSearch = OrderSearch::BranchAndBound;
        const AnalyticArcValidator validator(problem.ports.z, problem.tissue, problem.spheres, problem.radius);
        const SearchSettings settings = settingsFor(problem, 1);
        const MultiTargetSearch search(problem.radius, problem.targets, &validator, settings);
        const detail::ChainGrowth growth(problem.radius, problem.targets, &validator, settings);
        const std::vector<double> rotations = rotationsOf(settings.rotationSamples);
        for (std::size_t p = 0; p < problem.ports.size(); ++p)
        {
            const Eigen::Vector3d port = problem.ports.port(p);
            const std::optional<InsertionChain> quick = detail::beamSearch(growth, port, rotations, 16);
            for (const int polls : {1, 40, 400})
            {
                int asked = 0;
                const StopRequest stop = [&asked, polls] { return ++asked > polls; };
                bool finished = true;
                const BestChains got = search.bestChainsOverOrders(port, stop, &finished);
                if (finished)
                    continue;
                ++ports;
                if (quick)
                {
                    ASSERT_TRUE(got.best.has_value()) << "seed " << seed << ", port " << p;
                    EXPECT_LE(got.best->damage(), quick->damage()) << "seed " << seed << ", port " << p;
                }
                detail::BranchAndBound partial(growth, port, rotations, stop);
                asked = 0;
                const BestChains own = partial.solve();
                worseBefore += quick && own.best && own.best->damage() > quick->damage() ? 1 : 0;
            }
        }
    }
    EXPECT_GT(ports, 0u);
    EXPECT_GT(worseBefore, 0u);  // branch and bound's own plan so far is sometimes the worse
}

namespace
{
    /** The analytic checks, and with \e sieve also the refusal of short arcs and of about one
        arc in four (by the bits of its centre), so that many chains of a state are refused while
        others are not; \e cheap or not, as a mesh's or an OMPL checker's is not (branch and
        bound then merges no chains). */
    class TestValidator : public ArcValidator
    {
    public:
        TestValidator(const ArcValidator &exact, bool sieve, bool cheap) : exact_(exact), sieve_(sieve), cheap_(cheap)
        {
        }
        bool isArcValid(const Arc &arc) const override
        {
            std::uint64_t bits = 0;
            const double x = arc.center.x() + arc.center.y() + arc.center.z();
            std::memcpy(&bits, &x, sizeof bits);
            return exact_.isArcValid(arc) &&
                   (!sieve_ || (arc.angle > 0.3 && (bits * 0x9e3779b97f4a7c15ULL) >> 62 != 0));
        }
        bool isSegmentValid(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const override
        {
            return exact_.isSegmentValid(a, b);
        }
        bool isCheap() const override
        {
            return cheap_;
        }

    private:
        const ArcValidator &exact_;
        bool sieve_, cheap_;
    };
}  // namespace

TEST(BranchAndBound, ChainsMergedByStateChangeNoAnswer)
{
    // Merging chains by state (SearchSettings::mergeStatesFrom) must give what the search gives
    // without it, bit for bit: the best chain and the best of the pattern, and the ties noted.
    std::array<std::size_t, 4> merged{};  // by validator
    std::size_t compared = 0;
    for (const std::uint64_t seed : {1, 2, 3})
        for (const std::size_t n : {6, 7})
        {
            Problem problem = randomProblem(testing_support::seededSpec(10 * seed + n, n, 2 * seed, 2, 24));
            problem.treeOfArcs = seed != 2;
            if (seed == 3)
                problem.limits.maxSpins = unsigned(n + 2);  // binds for trees that spin back
            const AnalyticArcValidator exact(problem.ports.z, problem.tissue, problem.spheres, problem.radius);
            const TestValidator dear(exact, false, false), sieve(exact, true, true), dearSieve(exact, true, false);
            const std::array<const ArcValidator *, 4> validators{&exact, &dear, &sieve, &dearSieve};
            for (std::size_t v = 0; v < validators.size(); ++v)
            {
                const ArcValidator *validator = validators[v];
                SearchSettings settings = settingsFor(problem, 1);
                settings.alsoPattern = true;
                SearchSettings mergingSettings = settings;
                settings.mergeStatesFrom = n + 1;
                mergingSettings.mergeStatesFrom = 0;
                const detail::ChainGrowth growth(problem.radius, problem.targets, validator, settings);
                const detail::ChainGrowth mergingGrowth(problem.radius, problem.targets, validator, mergingSettings);
                const std::vector<double> rotations = rotationsOf(settings.rotationSamples);
                for (std::size_t p = 0; p < problem.ports.size(); ++p)
                {
                    SCOPED_TRACE("seed " + std::to_string(seed) + ", " + std::to_string(n) + " targets, port " +
                                 std::to_string(p) + ", validator " + std::to_string(v));
                    const Eigen::Vector3d port = problem.ports.port(p);
                    detail::BranchAndBound plain(growth, port, rotations);
                    detail::BranchAndBound merging(mergingGrowth, port, rotations);
                    const BestChains expected = plain.solve();
                    const BestChains got = merging.solve();
                    EXPECT_EQ(plain.mergedAway(), 0u);
                    merged[v] += merging.mergedAway();
                    EXPECT_EQ(chainDifference(got.best, expected.best), "");
                    EXPECT_EQ(chainDifference(got.pattern, expected.pattern), "");
                    EXPECT_EQ(merging.tiedBest(), plain.tiedBest());
                    EXPECT_EQ(merging.tiedPattern(), plain.tiedPattern());
                    if (!got.best)
                        continue;
                    ++compared;
                    const replay::Report report = testing_support::replayInProblem(Plan::fromChain(*got.best), problem);
                    EXPECT_TRUE(report.ok) << report.summary();
                }
            }
        }
    EXPECT_GE(compared, 30u);
    // The merging was put to the test with each cheap validator; dear checks merge nothing.
    EXPECT_GT(merged[0], 0u);
    EXPECT_EQ(merged[1], 0u);
    EXPECT_GT(merged[2], 0u);
    EXPECT_EQ(merged[3], 0u);
}
