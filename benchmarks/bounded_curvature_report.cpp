// Bounded curvature (needle.steering "bounded_curvature") beside the paper's constant
// curvature, measured in one run, for docs/results.md:
//  1. Example 1 (or the problem given): damage, order and port of the paper's pattern and of the
//     tree of arcs under each steering, the time of each map, and a lower bound on the damage of
//     any one-puncture plan: the Euclidean Steiner tree joining the targets to the port
//     rectangle (curvature ignored), so the reader sees how far the whole family can be from
//     optimal;
//  2. single targets from a fixed pose (a seeded battery): the length of needleplan's
//     duty-cycled steering (the search's CS path) against the closed form transcribed here, and
//     against the one arc of radius >= R the needle could also follow;
//  3. seeded random problems: each steering's best damage, the ratio, how often a plan uses a
//     straight piece.
// Usage: bounded_curvature_report [PROBLEM.json] [CASES]
#include "needleplan/geometry/PointSteering.h"
#include "needleplan/plan/Plan.h"
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/plan/RandomProblem.h"
#include "needleplan/search/AnalyticArcValidator.h"
#include "needleplan/search/MultiTargetSearch.h"
#include "needleplan/search/SearchSettingsFor.h"
#include "support/ProgramArguments.h"
#include "support/TimedSearch.h"

#include <nlopt.hpp>

#include <Eigen/Geometry>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

using namespace needleplan;

namespace
{
    constexpr double kPi = 3.14159265358979323846;

    using Run = benchmark_support::TimedSearch;

    Run solve(const Problem &problem, Steering steering, unsigned threads)
    {
        SearchSettings settings = searchSettingsFor(problem, threads);
        settings.steering = steering;
        settings.alsoPattern = true;
        return benchmark_support::timedSearch(problem, settings);
    }

    std::string orderText(const std::vector<int> &order)
    {
        std::string text;
        for (int t : order)
            text += (text.empty() ? "" : "-") + std::to_string(t + 1);
        return text;
    }

    int straightPieces(const InsertionChain &chain)
    {
        int count = 0;
        for (const ChainArc &a : chain.arcs)
            count += a.straight > 0.0 ? 1 : 0;
        return count;
    }

    void printChain(const char *what, const std::optional<InsertionChain> &chain, double seconds)
    {
        if (!chain)
        {
            std::printf("  %-34s %s\n", what, "no plan");
            return;
        }
        std::printf("  %-34s %10.5f  %-7s (%.4f, %.4f)  %d straight  %8.3f s\n", what, chain->damage(),
                    orderText(chain->order).c_str(), chain->port.x(), chain->port.y(), straightPieces(*chain), seconds);
    }

    // --- The Steiner lower bound --------------------------------------------------------
    // Any one-puncture plan's channel is a connected set holding the port and every target, so
    // its length is at least that of a Steiner minimal tree of the targets and one point of the
    // port rectangle. For a fixed topology the tree's length is a convex function of the
    // Steiner points and the port (a sum of norms of affine maps) over a convex set, so a local
    // minimiser finds the global minimum; the minimum over the full topologies (degenerate
    // trees are their limits) is the Steiner tree. The norms are smoothed by eps to make the
    // objective differentiable; each smoothed norm exceeds the norm by at most eps, so the
    // bound below subtracts eps per edge.

    constexpr double kSmoothing = 1e-9;

    /** A topology: edges between terminals 0..n-1 (targets, then the port) and Steiner points n... */
    struct Topology
    {
        int terminals{0};
        int steiner{0};
        std::vector<std::array<int, 2>> edges;
    };

    struct TreeData
    {
        const Topology *topology;
        const std::vector<Eigen::Vector3d> *targets;
        double portZ;
    };

    /** Variables: port x, y, then each Steiner point's x, y, z. */
    Eigen::Vector3d vertexOf(const TreeData &d, const std::vector<double> &x, int v)
    {
        const int n = int(d.targets->size());
        if (v < n)
            return (*d.targets)[std::size_t(v)];
        if (v == n)
            return Eigen::Vector3d(x[0], x[1], d.portZ);
        const std::size_t k = 2 + 3 * std::size_t(v - n - 1);
        return Eigen::Vector3d(x[k], x[k + 1], x[k + 2]);
    }

    double treeLength(const std::vector<double> &x, std::vector<double> &grad, void *data)
    {
        const TreeData &d = *static_cast<const TreeData *>(data);
        const int n = int(d.targets->size());
        if (!grad.empty())
            std::fill(grad.begin(), grad.end(), 0.0);
        double length = 0.0;
        auto addGradient = [&](int v, const Eigen::Vector3d &g) {
            if (v < n || grad.empty())
                return;
            if (v == n)
            {
                grad[0] += g.x();
                grad[1] += g.y();
                return;
            }
            const std::size_t k = 2 + 3 * std::size_t(v - n - 1);
            for (int i = 0; i < 3; ++i)
                grad[k + std::size_t(i)] += g[i];
        };
        for (const auto &e : d.topology->edges)
        {
            const Eigen::Vector3d delta = vertexOf(d, x, e[0]) - vertexOf(d, x, e[1]);
            const double norm = std::sqrt(delta.squaredNorm() + kSmoothing * kSmoothing);
            length += norm;
            addGradient(e[0], delta / norm);
            addGradient(e[1], -delta / norm);
        }
        return length;
    }

    /** The full Steiner topologies of three or four terminals (0..m-1), Steiner points from m. */
    std::vector<Topology> fullTopologies(int m)
    {
        std::vector<Topology> all;
        if (m == 2)
            all.push_back({2, 0, {{0, 1}}});
        else if (m == 3)
            all.push_back({3, 1, {{0, 3}, {1, 3}, {2, 3}}});
        else if (m == 4)
            for (const auto &pair : {std::array<int, 4>{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2}})
                all.push_back({4, 2, {{pair[0], 4}, {pair[1], 4}, {4, 5}, {pair[2], 5}, {pair[3], 5}}});
        return all;
    }

    /** The Steiner bound for up to three targets, or NaN for more. */
    double steinerLowerBound(const std::vector<Eigen::Vector3d> &targets, const PortGrid &ports)
    {
        const int m = int(targets.size()) + 1;
        const std::vector<Topology> topologies = fullTopologies(m);
        if (topologies.empty())
            return std::nan("");
        Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
        for (const Eigen::Vector3d &t : targets)
            centroid += t / double(targets.size());
        double best = std::numeric_limits<double>::infinity();
        for (const Topology &topology : topologies)
        {
            const unsigned dim = 2 + 3 * unsigned(topology.steiner);
            nlopt::opt opt(nlopt::LD_SLSQP, dim);
            std::vector<double> lo(dim, -HUGE_VAL), hi(dim, HUGE_VAL);
            lo[0] = ports.xMin, hi[0] = ports.xMax, lo[1] = ports.yMin, hi[1] = ports.yMax;
            opt.set_lower_bounds(lo);
            opt.set_upper_bounds(hi);
            TreeData data{&topology, &targets, ports.z};
            opt.set_min_objective(treeLength, &data);
            opt.set_xtol_abs(1e-12);
            opt.set_ftol_abs(1e-15);
            opt.set_maxeval(20000);
            std::vector<double> x(dim);
            x[0] = 0.5 * (ports.xMin + ports.xMax);
            x[1] = 0.5 * (ports.yMin + ports.yMax);
            for (unsigned k = 2; k < dim; ++k)
                x[k] = centroid[int((k - 2) % 3)];
            double value = 0.0;
            try
            {
                opt.optimize(x, value);
            }
            catch (const std::exception &)
            {
                std::vector<double> noGradient;
                value = treeLength(x, noGradient, &data);  // NLopt's roundoff stop: keep its last point
            }
            best = std::min(best, value - kSmoothing * double(topology.edges.size()));
        }
        return best;
    }

    // --- Single targets from a fixed pose ------------------------------------------------

    /** The closed form of docs/geometry.md, transcribed here: length of the shortest path of
        curvature <= 1/R to a point (along, across) in the tip's plane, or +inf inside the torus. */
    double closedForm(double along, double across, double radius)
    {
        const double squared = along * along + across * across - 2.0 * across * radius;
        if (squared < 0.0)
            return std::numeric_limits<double>::infinity();
        const double tangent = std::sqrt(squared);
        double sweep = std::atan2(across - radius, along) + 0.5 * kPi - std::atan2(tangent, radius);
        sweep = std::fmod(sweep + 4.0 * kPi, 2.0 * kPi);
        if (sweep > 2.0 * kPi - 1e-12)
            sweep = 0.0;
        return radius * sweep + tangent;
    }

    /** The one arc tangent to the heading through the point (radius >= R, at most a half
        turn), or +inf where there is none. */
    double singleArc(double along, double across, double radius)
    {
        const double d2 = along * along + across * across;
        const double phi = std::atan2(across, along);  // chord against the heading
        if (phi > 0.5 * kPi || 2.0 * across * radius > d2)
            return std::numeric_limits<double>::infinity();
        return phi < 1e-9 ? std::sqrt(d2) : std::sqrt(d2) * phi / std::sin(phi);
    }

    void singleTargetBattery(int cases)
    {
        std::mt19937_64 rng(14);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        std::normal_distribution<double> normal(0.0, 1.0);
        double worst = 0.0, savingSum = 0.0, savingMax = 0.0;
        int reachedCs = 0, reachedArc = 0, both = 0;
        for (int i = 0; i < cases; ++i)
        {
            const double radius = 0.5 + 2.5 * unit(rng);
            Eigen::Vector3d heading(normal(rng), normal(rng), normal(rng));
            heading.normalize();
            const Eigen::Vector3d bevel = heading.unitOrthogonal();
            const Eigen::Vector3d start(unit(rng), unit(rng), unit(rng));
            const Eigen::Vector3d point = start + 3.0 * radius * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
            const Eigen::Vector3d d = point - start;
            const double along = d.dot(heading);
            const double across = (d - along * heading).norm();
            const double exact = closedForm(along, across, radius);
            const PointSteering steering = steerTowards(TipFrame(start, heading, bevel), point, radius, true);
            if (!std::isfinite(exact))
                continue;
            ++reachedCs;
            worst = std::max(worst, std::abs(steering.length - exact) / radius);
            const double arc = singleArc(along, across, radius);
            if (std::isfinite(arc))
            {
                ++reachedArc;
                ++both;
                const double saving = (arc - exact) / arc;
                savingSum += saving;
                savingMax = std::max(savingMax, saving);
            }
        }
        std::printf("single targets from a fixed pose (%d seeded poses and points, R in [0.5, 3]):\n", cases);
        // The check: tip at the origin heading +z, target (0.5, 0, 1.5), R = 1.5.
        const PointSteering check = steerTowards(TipFrame(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
                                                          Eigen::Vector3d::UnitX()),
                                                 Eigen::Vector3d(0.5, 0.0, 1.5), 1.5, true);
        std::printf("  check (0.5, 0, 1.5) from the origin heading +z, R = 1.5: CS %.5f, one arc %.5f\n", check.length,
                    singleArc(1.5, 0.5, 1.5));
        std::printf("  reached by the CS path (outside the torus): %d; by one arc of radius >= R: %d\n", reachedCs,
                    reachedArc);
        std::printf("  needleplan's steering against the closed form: largest difference %.2e R\n", worst);
        std::printf("  the CS path is shorter than the one arc by %.3f %% on average, %.3f %% at most (%d points)\n\n",
                    100.0 * savingSum / std::max(1, both), 100.0 * savingMax, both);
    }

    void randomBattery(int cases)
    {
        std::printf("seeded random problems (R = 1.5, 1 x 1 x 2 tissue, 11 x 11 ports, N12 = 36):\n");
        std::printf("  %-6s %-8s %-8s %12s %12s %9s %9s %10s\n", "seed", "targets", "spheres", "constant", "bounded",
                    "ratio", "straight", "time ratio");
        int improved = 0, compared = 0;
        double worstRatio = 0.0, timeConstant = 0.0, timeBounded = 0.0;
        for (int seed = 1; seed <= cases; ++seed)
        {
            RandomProblemSpec spec;
            spec.seed = std::uint64_t(seed);
            spec.targets = 2 + std::size_t(seed % 3);
            spec.spheres = std::size_t(seed % 3);
            spec.rotationSamples = 36;
            const Problem problem = randomProblem(spec);
            const Run constant = solve(problem, Steering::ConstantCurvature, 2);
            const Run bounded = solve(problem, Steering::BoundedCurvature, 2);
            timeConstant += constant.seconds;
            timeBounded += bounded.seconds;
            const double a = constant.result.best ? constant.result.best->damage() : std::nan("");
            const double b = bounded.result.best ? bounded.result.best->damage() : std::nan("");
            const int straight = bounded.result.best ? straightPieces(*bounded.result.best) : 0;
            std::printf("  %-6d %-8zu %-8zu %12.6f %12.6f %9.6f %9d %10.2f\n", seed, spec.targets, spec.spheres, a, b,
                        b / a, straight, bounded.seconds / constant.seconds);
            if (std::isfinite(a) && std::isfinite(b))
            {
                ++compared;
                improved += b < a - 1e-12 ? 1 : 0;
                worstRatio = std::max(worstRatio, b / a);
            }
        }
        std::printf("  bounded better on %d of %d, never worse: %s; time bounded / constant over the battery: %.2fx\n",
                    improved, compared, worstRatio <= 1.0 + 1e-12 ? "yes" : "NO", timeBounded / timeConstant);
    }
}  // namespace

static int run(int argc, char **argv)
{
    const benchmark_support::PositionalArguments arguments("bounded_curvature_report", argc, argv,
                                                           {"PROBLEM.json", "CASES"});
    const std::string path = arguments.text(0, NEEDLEPLAN_EXAMPLE1);
    const int cases = int(arguments.count(1, 12, 1));
    const Problem problem = readProblemFile(path);
    std::printf("%s: %zu targets, %zu x %zu ports, N12 = %u, 2 threads\n", path.c_str(), problem.targets.size(),
                problem.ports.nx, problem.ports.ny, problem.rotationSamples);
    std::printf("  %-34s %10s  %-7s %-17s %-10s %10s\n", "", "damage", "order", "port", "pieces", "map time");
    const Run constant = solve(problem, Steering::ConstantCurvature, 2);
    const Run bounded = solve(problem, Steering::BoundedCurvature, 2);
    printChain("constant curvature, paper's pattern", constant.result.bestPattern, constant.seconds);
    printChain("constant curvature, tree of arcs", constant.result.best, constant.seconds);
    printChain("bounded curvature, paper's pattern", bounded.result.bestPattern, bounded.seconds);
    printChain("bounded curvature, tree of arcs", bounded.result.best, bounded.seconds);
    const double bound = steinerLowerBound(problem.targets, problem.ports);
    std::printf("  %-34s %10.5f", "lower bound (Steiner tree)", bound);
    if (bounded.result.best && std::isfinite(bound))
        std::printf("  (the best plan's damage is %.1f %% above it)",
                    100.0 * (bounded.result.best->damage() / bound - 1.0));
    std::printf("\n  map time bounded / constant: %.2fx\n\n", bounded.seconds / constant.seconds);
    singleTargetBattery(10000);
    randomBattery(cases);
    return 0;
}

int main(int argc, char **argv)
{
    return benchmark_support::guardedMain("bounded_curvature_report", argc, argv, run);
}
