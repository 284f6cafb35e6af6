// Bounded curvature in the multi-target search (needle.steering "bounded_curvature"): the
// turning points against a dense scan of each channel piece, never worse than the paper's
// constant curvature at any port, every plan replayed independently (targets to 1e-9 R, every
// curvature in [0, 1/R], in the tissue, clear of obstacles, within the limits).
#include "needleplan/geometry/BoundedTurningPoints.h"
#include "needleplan/geometry/CsPath.h"
#include "needleplan/geometry/FirstArcFamily.h"
#include "needleplan/plan/PlanSampling.h"
#include "needleplan/plan/PlanWriter.h"
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/plan/ProblemWriter.h"
#include "needleplan/plan/RandomProblem.h"
#include "needleplan/search/AnalyticArcValidator.h"
#include "needleplan/search/MultiTargetSearch.h"
#include "needleplan/search/SearchSettingsFor.h"
#include "needleplan/solver/ProblemSolver.h"
#include "support/PlanChecks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

using namespace needleplan;

namespace
{
    constexpr double kPi = 3.14159265358979323846;

    /** The least L over a dense scan of the insertion's parameters [0, upTo]. */
    double denseMinimum(const CsPath &insertion, double upTo, const Eigen::Vector3d &target, int samples)
    {
        double least = std::numeric_limits<double>::infinity();
        for (int i = 0; i <= samples; ++i)
        {
            const double u = upTo * double(i) / double(samples);
            least = std::min(least, shortestCsLength(insertion.frameAt(u), target, insertion.arc.radius));
        }
        return least;
    }

    /** The least L over the candidates boundedTurningPoints offers. */
    double candidateMinimum(const CsPath &insertion, double upTo, const Eigen::Vector3d &target)
    {
        double least = std::numeric_limits<double>::infinity();
        for (double u : boundedTurningPoints(insertion, upTo, target))
        {
            EXPECT_GE(u, 0.0);
            EXPECT_LE(u, upTo + 1e-12);
            least = std::min(least, shortestCsLength(insertion.frameAt(u), target, insertion.arc.radius));
        }
        return least;
    }

    Eigen::Vector3d randomUnit(std::mt19937_64 &rng)
    {
        std::normal_distribution<double> n(0.0, 1.0);
        Eigen::Vector3d v;
        do
            v = Eigen::Vector3d(n(rng), n(rng), n(rng));
        while (v.norm() < 1e-6);
        return v.normalized();
    }

    /** A random channel insertion (an arc of radius R from the origin, then a straight piece;
        every fifth without the arc, every third without the straight piece) and a target near it. */
    struct RandomChannel
    {
        double radius;
        CsPath insertion;
        Eigen::Vector3d target;
    };

    RandomChannel randomChannel(std::mt19937_64 &rng, int trial)
    {
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        RandomChannel c;
        c.radius = 0.5 + 2.0 * unit(rng);
        const Eigen::Vector3d heading = randomUnit(rng);
        const TipFrame start(Eigen::Vector3d::Zero(), heading, heading.cross(randomUnit(rng)).normalized());
        c.insertion.reachable = true;
        c.insertion.arc = Arc::fromTip(start, c.radius, trial % 5 == 0 ? 0.0 : kPi * unit(rng));
        c.insertion.straight = trial % 3 == 0 ? 0.0 : 2.0 * c.radius * unit(rng);
        c.target = 3.0 * c.radius * Eigen::Vector3d(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
        return c;
    }

    /** Problem \e spec with bounded curvature, as a document and as the reader gives it back. */
    Problem bounded(Problem problem)
    {
        problem.steering = Steering::BoundedCurvature;
        return parseProblem(problemToJson(problem), "bounded", ".");
    }

    /** A bounded-curvature problem with one target, no tissue box and \e ports. */
    Problem oneTarget(double radius, const Eigen::Vector3d &target, const PortGrid &ports)
    {
        Problem problem;
        problem.radius = radius;
        problem.steering = Steering::BoundedCurvature;
        problem.targets = {target};
        problem.ports = ports;
        return problem;
    }

    void expectReplays(const Plan &plan, const Problem &problem)
    {
        ASSERT_TRUE(plan.feasible) << plan.reason;
        const replay::Report report = testing_support::replayInProblem(plan, problem);
        EXPECT_TRUE(report.ok) << report.summary() << planToJson(plan);
        EXPECT_LE(report.maxTargetError, 1e-9 * problem.radius);
        EXPECT_NEAR(report.tissueDamage, plan.tissueDamage, 1e-12 * std::max(1.0, plan.tissueDamage));
        for (const PlanStep &step : plan.steps)
            if (step.curvature)
            {
                EXPECT_GE(*step.curvature, 0.0);
                EXPECT_LE(*step.curvature, 1.0 / problem.radius);
            }
    }
}  // namespace

TEST(BoundedCurvature, TurningPointsHoldTheMinimumOfADenseScan)
{
    // Random channel insertions (an arc of radius R, then a straight piece) and targets: no
    // point of a dense scan of the channel gives a shorter next insertion than the candidates.
    std::mt19937_64 rng(20261216);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int compared = 0;
    for (int trial = 0; trial < 1500; ++trial)
    {
        const RandomChannel channel = randomChannel(rng, trial);
        const double radius = channel.radius;
        const CsPath &insertion = channel.insertion;
        const Eigen::Vector3d &target = channel.target;
        const double upTo = insertion.endParam() * (trial % 4 == 0 ? unit(rng) : 1.0);
        const double dense = denseMinimum(insertion, upTo, target, 4000);
        const double found = candidateMinimum(insertion, upTo, target);
        if (!std::isfinite(dense))
        {
            EXPECT_FALSE(std::isfinite(found)) << "trial " << trial;
            continue;
        }
        ++compared;
        ASSERT_TRUE(std::isfinite(found)) << "trial " << trial << ": the scan reaches the target, no candidate does";
        EXPECT_LE(found, dense + 1e-9 * radius) << "trial " << trial;
    }
    EXPECT_GT(compared, 1000);
}

TEST(BoundedCurvature, TurningPointsUnderLimitsHoldTheEndsOfTheAllowedStretches)
{
    // Under a limit on the next insertion's arc angle, or on its depth, the least L over a
    // stretch of allowed points may lie where a refusal ends it, which is no minimum of L: where
    // the limits refuse a candidate, a dense scan's every such stretch end has a candidate
    // there, as short and itself allowed.
    std::mt19937_64 rng(20261225);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    constexpr int kSamples = 4000;
    int ends = 0, newCandidates = 0;
    for (int trial = 0; trial < 3000; ++trial)
    {
        const RandomChannel channel = randomChannel(rng, trial);
        const double radius = channel.radius;
        const CsPath &insertion = channel.insertion;
        const Eigen::Vector3d &target = channel.target;
        const double maxSweep = kPi * (0.05 + 0.9 * unit(rng));
        const double maxZ = target.z() + radius * unit(rng);
        const bool byDepth = trial % 2 == 1;
        // How far a path breaks the limit: it keeps to it where this is <= 0.
        const auto excess = [&](const CsPath &path) {
            if (!byDepth)
                return path.arc.angle - maxSweep;
            const double endZ = path.arc.end().z() + path.straight * path.arc.headingAt(path.arc.angle).z();
            return std::max(path.arc.rangeAlong(Eigen::Vector3d::UnitZ()).second, endZ) - maxZ;
        };
        const auto allowed = [&](const CsPath &path) { return !(excess(path) > 0.0); };
        const double upTo = insertion.endParam();
        const std::vector<double> candidates = boundedTurningPoints(insertion, upTo, target, excess);
        const std::vector<double> unlimited = boundedTurningPoints(insertion, upTo, target);
        // Where the limits allow every candidate, the least L of each piece is one: nothing is added.
        const bool refusesOne = std::any_of(unlimited.begin(), unlimited.end(), [&](double u) {
            const CsPath path = shortestCsPath(insertion.frameAt(u), target, radius);
            return path.reachable && !allowed(path);
        });
        if (!refusesOne)
        {
            EXPECT_EQ(candidates, unlimited) << "trial " << trial;
            continue;
        }
        newCandidates += int(candidates.size() - unlimited.size());
        std::vector<CsPath> paths;
        for (int i = 0; i <= kSamples; ++i)
            paths.push_back(shortestCsPath(insertion.frameAt(upTo * double(i) / kSamples), target, radius));
        const auto isAllowed = [&](int i) { return paths[std::size_t(i)].reachable && allowed(paths[std::size_t(i)]); };
        const auto isRefused = [&](int i) {
            return paths[std::size_t(i)].reachable && !allowed(paths[std::size_t(i)]);
        };
        // Sample i ends an allowed stretch where sample i + step is refused and L falls towards it.
        const auto expectCandidateAt = [&](int i, int step) {
            const double L = paths[std::size_t(i)].length();
            if (!isRefused(i + step) || !(L < paths[std::size_t(i - step)].length()) || !isAllowed(i - step))
                return;
            ++ends;
            const double u = upTo * double(i) / kSamples, spacing = upTo / kSamples;
            bool found = false;
            for (double c : candidates)
            {
                const CsPath path = shortestCsPath(insertion.frameAt(c), target, radius);
                found = found || (std::abs(c - u) <= spacing && path.reachable && allowed(path) &&
                                  path.length() <= L + 1e-9 * radius);
            }
            EXPECT_TRUE(found) << "trial " << trial << ": no candidate at the allowed stretch's end u = " << u;
        };
        for (int i = 1; i < kSamples; ++i)
            if (isAllowed(i))
            {
                expectCandidateAt(i, 1);
                expectCandidateAt(i, -1);
            }
    }
    EXPECT_GT(ends, 100);
    EXPECT_GT(newCandidates, 100);
}

TEST(BoundedCurvature, AnAllowedStretchNarrowerThanTheScanStillGivesItsEnds)
{
    // Found by a review: under an angle and a depth limit the only allowed points of this
    // channel lie in [0.1945, 0.2794], between two of the scan's points, both refused; every
    // plain candidate is refused, so without the stretch's ends no plan would go on from here.
    const double radius = 1.0, maxSweep = 0.4204, maxZ = 1.6939;
    const TipFrame from(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1676, -0.4423, 0.8811).normalized(),
                        Eigen::Vector3d(-0.3704, 0.8000, 0.4720));
    const CsPath insertion = shortestCsPath(from, Eigen::Vector3d(0.5096, -1.9333, -0.7163), radius);
    const Eigen::Vector3d target(-0.2100, -1.5727, 1.4849);
    const auto excess = [&](const CsPath &path) {
        const double endZ = path.arc.end().z() + path.straight * path.arc.headingAt(path.arc.angle).z();
        const double deepest = std::max(path.arc.rangeAlong(Eigen::Vector3d::UnitZ()).second, endZ);
        return std::max(path.arc.angle - maxSweep, deepest - maxZ);
    };
    // The dense scan's least L over the allowed points.
    double least = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 20000; ++i)
    {
        const CsPath path = shortestCsPath(insertion.frameAt(insertion.endParam() * i / 20000.0), target, radius);
        if (path.reachable && !(excess(path) > 0.0))
            least = std::min(least, path.length());
    }
    ASSERT_TRUE(std::isfinite(least));
    double best = std::numeric_limits<double>::infinity();
    for (double u : boundedTurningPoints(insertion, insertion.endParam(), target, excess))
    {
        const CsPath path = shortestCsPath(insertion.frameAt(u), target, radius);
        if (!path.reachable || excess(path) > 0.0)
            continue;
        best = std::min(best, path.length());
        // Replayed: the tip at u, spun and inserted along the arc and then straight, is at the target.
        TipFrame tip = insertion.frameAt(u);
        tip.spin(path.spin);
        tip.insert(path.arc.length(), radius);
        tip.bend(path.straight, 0.0);
        EXPECT_LT((tip.position() - target).norm(), 1e-9 * radius) << u;
    }
    EXPECT_LE(best, least + 1e-9);
    EXPECT_GE(best, least - 1e-3);  // the scan's spacing
}

TEST(BoundedCurvature, SlopeIsTheDerivativeOfTheLength)
{
    // dL/ds in closed form against central differences, on arcs and straight pieces.
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int checked = 0;
    for (int trial = 0; trial < 2000; ++trial)
    {
        const double radius = 0.5 + unit(rng);
        const Eigen::Vector3d heading = randomUnit(rng);
        const TipFrame start(Eigen::Vector3d::Zero(), heading, heading.cross(randomUnit(rng)).normalized());
        CsPath insertion{true, 0.0, Arc::fromTip(start, radius, 0.5 + 2.0 * unit(rng)), radius * unit(rng)};
        const Eigen::Vector3d target = 3.0 * radius * Eigen::Vector3d(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng));
        const double u = insertion.endParam() * (0.05 + 0.9 * unit(rng));
        const double h = 1e-6;
        const double up = shortestCsLength(insertion.frameAt(u + h), target, radius);
        const double down = shortestCsLength(insertion.frameAt(u - h), target, radius);
        const double slope = boundedTurningSlope(insertion, u, target);
        if (!std::isfinite(up) || !std::isfinite(down) || std::abs(u - insertion.arc.angle) < 2 * h)
            continue;
        ++checked;
        EXPECT_NEAR(slope, (up - down) / (2.0 * h * radius), 1e-5) << "trial " << trial << " u " << u;
    }
    EXPECT_GT(checked, 1000);
}

TEST(BoundedCurvature, NeverWorseThanConstantCurvatureAtAnyPort)
{
    // Bounded curvature offers every chain of the paper's model (each of its arcs is the CS
    // path from its own heading), so at every port and order its damage is at most that one.
    for (std::uint64_t seed = 1; seed <= 12; ++seed)
    {
        RandomProblemSpec spec;
        spec.seed = seed;
        spec.targets = 2 + seed % 2;
        spec.spheres = seed % 3;
        spec.ports = PortGrid{0.0, 1.0, 0.0, 1.0, 0.0, 5, 5};
        spec.rotationSamples = 24;
        const Problem constant = randomProblem(spec);
        const Problem curved = bounded(constant);
        const AnalyticArcValidator validator(0.0, constant.tissue, constant.spheres, constant.radius);
        const SearchResult paper =
            MultiTargetSearch(constant.radius, constant.targets, &validator, searchSettingsFor(constant, 1))
                .run(constant.ports);
        const SearchResult free =
            MultiTargetSearch(curved.radius, curved.targets, &validator, searchSettingsFor(curved, 1))
                .run(curved.ports);
        ASSERT_EQ(paper.maps.perOrder.size(), free.maps.perOrder.size());
        for (std::size_t o = 0; o < paper.maps.perOrder.size(); ++o)
            for (std::size_t p = 0; p < constant.ports.size(); ++p)
            {
                const double a = paper.maps.perOrder[o][p], b = free.maps.perOrder[o][p];
                if (std::isfinite(a))
                    EXPECT_LE(b, a + 1e-12 * a) << "seed " << seed << " order " << o << " port " << p;
            }
        if (free.best)
            expectReplays(Plan::fromChain(*free.best), curved);
    }
}

TEST(BoundedCurvature, EveryPlanReplaysWithObstaclesAndLimits)
{
    int straightPieces = 0, plans = 0;
    for (std::uint64_t seed = 1; seed <= 16; ++seed)
    {
        RandomProblemSpec spec;
        spec.seed = 100 + seed;
        spec.targets = 1 + seed % 4;
        spec.spheres = 1 + seed % 3;
        spec.ports = PortGrid{0.2, 0.8, 0.2, 0.8, 0.0, 4, 4};
        spec.rotationSamples = 12;
        Problem problem = randomProblem(spec);
        problem.steering = Steering::BoundedCurvature;
        problem.needleDiameter = seed % 2 == 0 ? 0.02 : 0.0;
        if (seed % 4 == 1)
            problem.limits.maxEntryAngleDeg = 20.0;
        if (seed % 4 == 2)
            problem.limits.maxSpins = unsigned(problem.targets.size());
        const Solution solution = solveProblem(problem, 1 + seed % 2);
        if (!solution.plan.feasible)
        {
            EXPECT_FALSE(solution.plan.reason.empty());
            continue;
        }
        ++plans;
        expectReplays(solution.plan, problem);
        for (const PlanStep &step : solution.plan.steps)
            straightPieces += step.curvature && *step.curvature == 0.0 ? 1 : 0;
        // One thread or two: the same plan.
        EXPECT_EQ(planToJson(solveProblem(problem, 2 - seed % 2).plan), planToJson(solution.plan)) << "seed " << seed;
    }
    EXPECT_GT(plans, 10);
    EXPECT_GT(straightPieces, 0) << "no plan used a straight piece: the battery does not exercise bounded curvature";
}

TEST(BoundedCurvature, AnArcAngleLimitIsMetWhereTheAllowedTurnsEnd)
{
    // Found by a review: from the one port, every CS path at a minimum of its length bends more
    // than the 30 degrees allowed, yet a plan exists, turning where the bend reaches 30 degrees.
    Problem problem;
    problem.radius = 1.5;
    problem.steering = Steering::BoundedCurvature;
    problem.targets = {Eigen::Vector3d(0.44339233167785286, 0.31322836085829175, 0.8964051025934597),
                       Eigen::Vector3d(0.40338696797005813, 0.5381012162199605, 1.7144446394025774),
                       Eigen::Vector3d(0.7701542001194368, 0.5274640350609942, 1.5679511829130965)};
    problem.ports = PortGrid{0.5, 0.5, 0.0, 0.0, 0.0, 1, 1};
    problem.rotationSamples = 271;
    problem.tissue = AlignedBox{Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(1.0, 1.0, 2.0)};
    problem.limits.maxArcAngleDeg = 30.0;
    const Problem limited = parseProblem(problemToJson(problem), "arc limit", ".");
    const Solution solution = solveProblem(limited, 1);
    expectReplays(solution.plan, limited);
    const replay::Report report = testing_support::replayInProblem(solution.plan, limited);
    EXPECT_LE(report.maxArcAngleDeg, 30.0 + 1e-9);
    EXPECT_GT(report.maxArcAngleDeg, 30.0 - 1e-6) << "the plan turns where the bend reaches the limit";
    // A depth limit as well, on 3 x 3 ports: the search's own excess of both limits, replayed.
    problem.ports = PortGrid{0.3, 0.7, 0.0, 0.4, 0.0, 3, 3};
    problem.limits.maxArcAngleDeg = 40.0;
    problem.limits.maxDepth = 1.8;
    const Problem both = parseProblem(problemToJson(problem), "arc and depth limits", ".");
    const Solution bothSolution = solveProblem(both, 2);
    expectReplays(bothSolution.plan, both);
    EXPECT_LE(testing_support::replayInProblem(bothSolution.plan, both).maxArcAngleDeg, 40.0 + 1e-9);
}

TEST(BoundedCurvature, OneTargetIsReachedStraight)
{
    // Free heading, one target: the shortest insertion is the straight line from the best port.
    const Problem problem = oneTarget(1.5, Eigen::Vector3d(0.3, 0.4, 1.2), PortGrid{0.0, 1.0, 0.0, 1.0, 0.0, 11, 11});
    const Solution solution = solveProblem(problem, 1);
    expectReplays(solution.plan, problem);
    EXPECT_NEAR(solution.plan.tissueDamage, 1.2, 1e-12);  // the port (0.3, 0.4) straight above
    ASSERT_EQ(solution.plan.steps.size(), 1u);
    EXPECT_EQ(solution.plan.steps[0].curvature, 0.0);
}

TEST(BoundedCurvature, TheEntryConeIsRespected)
{
    // A target 31 degrees off the normal of a single port, a 10 degree entry cone: the insertion
    // starts on the cone's edge towards the target and curves (no arc of radius R = 0.5 joins
    // port and target, 1.17 apart, so the paper's needle has no plan at all).
    Problem problem = oneTarget(0.5, Eigen::Vector3d(0.6, 0.0, 1.0), PortGrid{0.0, 0.0, 0.0, 0.0, 0.0, 1, 1});
    problem.limits.maxEntryAngleDeg = 10.0;
    const Solution solution = solveProblem(problem, 1);
    expectReplays(solution.plan, problem);
    const double edge = 10.0 * kPi / 180.0;
    const Eigen::Vector3d heading(std::sin(edge), 0.0, std::cos(edge));
    EXPECT_NEAR((solution.plan.insertionDirection - heading).norm(), 0.0, 1e-12);
    const TipFrame port(Eigen::Vector3d::Zero(), heading, Eigen::Vector3d::UnitY());
    EXPECT_NEAR(solution.plan.tissueDamage, shortestCsLength(port, problem.targets[0], 0.5), 1e-12);
    EXPECT_GT(solution.plan.tissueDamage, problem.targets[0].norm());
    problem.steering = Steering::ConstantCurvature;
    EXPECT_FALSE(solveProblem(problem, 1).plan.feasible);
}

TEST(BoundedCurvature, ATemplateHoldsTheFirstHeading)
{
    // A needle-guide template along the skin normal: every plan enters along +z and still
    // reaches every target (bounded curvature); with constant curvature an arc of radius R from
    // that heading almost never meets a target.
    int plans = 0;
    for (std::uint64_t seed = 1; seed <= 6; ++seed)
    {
        RandomProblemSpec spec;
        spec.seed = 300 + seed;
        spec.targets = 1 + seed % 3;
        spec.ports = PortGrid{0.0, 1.0, 0.0, 1.0, 0.0, 9, 9};
        Problem problem = bounded(randomProblem(spec));
        SearchSettings settings = searchSettingsFor(problem, 1);
        settings.entryHeading = Eigen::Vector3d::UnitZ();
        const AnalyticArcValidator validator(0.0, problem.tissue, problem.spheres, problem.radius);
        const SearchResult held =
            MultiTargetSearch(problem.radius, problem.targets, &validator, settings).run(problem.ports);
        if (!held.best)
            continue;
        ++plans;
        const Plan plan = Plan::fromChain(*held.best);
        EXPECT_NEAR((plan.insertionDirection - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-15);
        expectReplays(plan, problem);
        // Never better than a free heading, which may choose the same one.
        const SearchResult free =
            MultiTargetSearch(problem.radius, problem.targets, &validator, searchSettingsFor(problem, 1))
                .run(problem.ports);
        ASSERT_TRUE(free.best);
        EXPECT_LE(free.best->damage(), held.best->damage() + 1e-12);
        settings.steering = Steering::ConstantCurvature;
        EXPECT_FALSE(MultiTargetSearch(problem.radius, problem.targets, &validator, settings).run(problem.ports).best);
    }
    EXPECT_GE(plans, 4);
}

TEST(BoundedCurvature, BadInputNamesTheField)
{
    const std::string base = R"({"needle": {"radius": 1.5, "steering": STEER}, "targets": [[0.3, 0.6, 1.5]],
        "ports": {"x": [0, 1], "y": [0, 1], "z": 0, "grid": [3, 3]}, "search": {"rotation_samples": 12 SEARCH}})";
    auto problemWith = [&](const std::string &steer, const std::string &search = "") {
        std::string text = base;
        text.replace(text.find("STEER"), 5, steer);
        text.replace(text.find(" SEARCH"), 7, search);
        return text;
    };
    EXPECT_NO_THROW(parseProblem(problemWith("\"bounded_curvature\""), "p", "."));
    EXPECT_NO_THROW(parseProblem(problemWith("\"constant_curvature\""), "p", "."));
    for (const std::string bad : {"\"duty_cycled\"", "1", "null", "[\"bounded_curvature\"]"})
    {
        try
        {
            parseProblem(problemWith(bad), "p", ".");
            ADD_FAILURE() << "accepted steering " << bad;
        }
        catch (const ProblemError &e)
        {
            EXPECT_NE(std::string(e.what()).find("needle.steering"), std::string::npos) << e.what();
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
        }
    }
    try
    {
        parseProblem(problemWith("\"bounded_curvature\"", R"(, "intermediate_turns": 1)"), "p", ".");
        ADD_FAILURE() << "accepted intermediate turns with bounded curvature";
    }
    catch (const ProblemError &e)
    {
        EXPECT_NE(std::string(e.what()).find("needle.steering"), std::string::npos) << e.what();
    }
    // A plan handed to the library's sampling with a curvature outside [0, 1/R], or NaN.
    Plan plan;
    plan.feasible = true;
    plan.radius = 1.5;
    plan.insertionDirection = Eigen::Vector3d::UnitZ();
    plan.bevelDirection = Eigen::Vector3d::UnitX();
    for (double bad : {-0.1, 1.0 / 1.5 + 1e-9, std::nan("")})
    {
        plan.steps = {{PlanStep::Action::Insert, 1.0, 0, bad}};
        EXPECT_THROW(sampleTipMotion(plan, 0.1), std::invalid_argument) << bad;
    }
    plan.steps = {{PlanStep::Action::Insert, 1.0, 0, 0.0}};
    EXPECT_NEAR((sampleTipPath(plan, 0.1).back().position() - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-15);
}
