// Times the full damage map of the paper's Example 1 (41 x 41 ports x 6 orders x 271
// rotations) in the paper's pattern with the reachability pre-filter on and off and with 1 and
// 2 threads, as a tree of arcs with 1 and 2 threads, and both with bounded curvature
// (needle.steering "bounded_curvature") on 2 threads. Each setting runs three times in the same
// run, in turns: with the plain enumeration of every chain (SearchSettings::fastEnumeration off),
// with the fast enumeration of every rotation (SearchSettings::rotationFloors off, the code before
// the floors) and with the default; their maps must be the same bit for bit. Prints the least
// time of each and the ratios. Usage: map_benchmark [PROBLEM.json] [REPEATS]
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/search/MultiTargetSearch.h"
#include "needleplan/search/AnalyticArcValidator.h"
#include "needleplan/solver/ProblemSolver.h"
#include "support/ProgramArguments.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

using namespace needleplan;

namespace
{
    struct Config
    {
        Config(bool tree_, bool filter_, unsigned threads_, Steering steering_ = Steering::ConstantCurvature)
          : tree(tree_), filter(filter_), threads(threads_), steering(steering_)
        {
        }
        bool tree;
        bool filter;
        unsigned threads;
        Steering steering;
        static constexpr int kRuns = 3;
        double seconds[kRuns]{0.0, 0.0, 0.0};  // plain enumeration, fast without floors, default
        SearchResult result[kRuns];
    };

    /** The least wall time of \e repeats map computations each with the plain enumeration, the
        fast one without and with the rotations' floors, taken in turns so that a load on the
        machine weighs on all alike (the least time is the one least disturbed by it). */
    void timeMaps(const Problem &problem, Config &config, int repeats)
    {
        const AnalyticArcValidator validator(problem.ports.z, problem.tissue, problem.spheres, problem.radius);
        SearchSettings settings = settingsFor(problem, config.threads);
        settings.reachabilityFilter = config.filter;
        settings.treeOfArcs = config.tree;
        settings.steering = config.steering;
        settings.fastEnumeration = false;
        const MultiTargetSearch plain(problem.radius, problem.targets, &validator, settings);
        settings.fastEnumeration = true;
        settings.rotationFloors = false;
        const MultiTargetSearch unfloored(problem.radius, problem.targets, &validator, settings);
        settings.rotationFloors = true;
        const MultiTargetSearch fast(problem.radius, problem.targets, &validator, settings);
        const MultiTargetSearch *searches[Config::kRuns] = {&plain, &unfloored, &fast};
        for (int k = 0; k < Config::kRuns; ++k)
            config.seconds[k] = std::numeric_limits<double>::infinity();
        for (int r = 0; r < repeats; ++r)
            for (int k = 0; k < Config::kRuns; ++k)
            {
                const auto start = std::chrono::steady_clock::now();
                config.result[k] = searches[k]->run(problem.ports);
                const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                config.seconds[k] = std::min(config.seconds[k], seconds);
            }
    }

    /** The maps and plans of two runs, bit for bit (doubles compared by their bits: +inf, -0). */
    bool sameBits(const SearchResult &a, const SearchResult &b)
    {
        auto same = [](const std::vector<double> &x, const std::vector<double> &y) {
            return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) == 0;
        };
        if (a.maps.perOrder.size() != b.maps.perOrder.size() || !same(a.maps.minimum, b.maps.minimum) ||
            a.maps.bestOrder != b.maps.bestOrder || a.bestPort != b.bestPort ||
            a.best.has_value() != b.best.has_value())
            return false;
        for (std::size_t o = 0; o < a.maps.perOrder.size(); ++o)
            if (!same(a.maps.perOrder[o], b.maps.perOrder[o]))
                return false;
        return !a.best || (a.best->damage() == b.best->damage() && a.best->rotation == b.best->rotation &&
                           a.best->order == b.best->order);
    }
}  // namespace

static int run(int argc, char **argv)
{
    const benchmark_support::PositionalArguments arguments("map_benchmark", argc, argv, {"PROBLEM.json", "REPEATS"});
    const std::string path = arguments.text(0, NEEDLEPLAN_EXAMPLE1);
    const int repeats = int(arguments.count(1, 5, 1));
    const Problem problem = readProblemFile(path);
    std::vector<Config> configs = {{false, true, 1},  {false, false, 1}, {false, true, 2},
                                   {false, false, 2}, {true, true, 1},   {true, true, 2},
                                   {false, true, 2, Steering::BoundedCurvature},
                                   {true, true, 2, Steering::BoundedCurvature}};
    const double firstArcs = double(problem.ports.size()) * double(MultiTargetSearch(problem.radius, problem.targets,
                                                                                     nullptr, {}).orders().size()) *
                             double(problem.rotationSamples);
    std::printf("damage map of %s: %zu ports x %u rotations, %.3g first arcs; least of %d runs each\n", path.c_str(),
                problem.ports.size(), problem.rotationSamples, firstArcs, repeats);
    std::printf("plain: every chain enumerated (fastEnumeration off); unfloored: every rotation enumerated\n"
                "fast (rotationFloors off); fast: the default. floors: unfloored / fast; speed-up: plain / fast\n\n");
    std::printf("  %-8s %-18s %-10s %-8s %10s %10s %10s %8s %9s %10s\n", "search", "steering", "pre-filter", "threads",
                "plain s", "unfloored", "fast s", "floors", "speed-up", "identical");
    bool identical = true;
    for (Config &c : configs)
    {
        timeMaps(problem, c, repeats);
        const bool same = sameBits(c.result[0], c.result[1]) && sameBits(c.result[0], c.result[2]);
        identical = identical && same;
        std::printf("  %-8s %-18s %-10s %-8u %10.4f %10.4f %10.4f %7.2fx %8.2fx %10s\n", c.tree ? "tree" : "pattern",
                    steeringName(c.steering), c.filter ? "on" : "off", c.threads, c.seconds[0], c.seconds[1],
                    c.seconds[2], c.seconds[1] / c.seconds[2], c.seconds[0] / c.seconds[2], same ? "yes" : "NO");
    }
    for (const Config &c : configs)
    {
        if (c.steering != Steering::ConstantCurvature)
            continue;
        const Config &first = c.tree ? configs[4] : configs[0];
        identical = identical && sameBits(c.result[2], first.result[2]);
    }
    auto ratio = [&](std::size_t a, std::size_t b, int k) {
        const int run = k == 0 ? 0 : 2;  // plain, or the default
        return configs[a].seconds[run] / configs[b].seconds[run];
    };
    std::printf("\nratios (same run; plain, fast):\n");
    std::printf("  pre-filter speed-up, 1 thread : %.2fx, %.2fx (off / on)\n", ratio(1, 0, 0), ratio(1, 0, 1));
    std::printf("  pre-filter speed-up, 2 threads: %.2fx, %.2fx (off / on)\n", ratio(3, 2, 0), ratio(3, 2, 1));
    std::printf("  2-thread speed-up, filter on  : %.2fx, %.2fx (1 / 2 threads)\n", ratio(0, 2, 0), ratio(0, 2, 1));
    std::printf("  2-thread speed-up, filter off : %.2fx, %.2fx (1 / 2 threads)\n", ratio(1, 3, 0), ratio(1, 3, 1));
    std::printf("  tree / pattern time, 2 threads: %.2fx, %.2fx\n", ratio(5, 2, 0), ratio(5, 2, 1));
    std::printf("  bounded / constant curvature, pattern, 2 threads: %.2fx, %.2fx\n", ratio(6, 2, 0), ratio(6, 2, 1));
    std::printf("  bounded / constant curvature, tree, 2 threads   : %.2fx, %.2fx\n", ratio(7, 5, 0), ratio(7, 5, 1));
    std::printf("  maps identical (plain and fast, and within a search): %s\n", identical ? "yes" : "NO");
    const SearchResult &pattern = configs[0].result[2], &tree = configs[4].result[2];
    if (pattern.best && tree.best)
        std::printf("  optimum tissue damage         : %.6f (pattern), %.6f (tree)\n", pattern.best->damage(),
                    tree.best->damage());
    const SearchResult &boundedPattern = configs[6].result[2], &boundedTree = configs[7].result[2];
    if (boundedPattern.best && boundedTree.best)
        std::printf("  with bounded curvature        : %.6f (pattern), %.6f (tree)\n", boundedPattern.best->damage(),
                    boundedTree.best->damage());
    return identical ? 0 : 1;
}

int main(int argc, char **argv)
{
    return benchmark_support::guardedMain("map_benchmark", argc, argv, run);
}
