// Scaling of the order search with the number of targets: for n = 3 ... 12 seeded random
// problems (plan/RandomProblem.h, the Example 1 setting), the time and damage of the
// exhaustive search (n! orders), of branch and bound (exact) and of the beam search with local
// improvement (heuristic), and the beam's gap to the exact optimum where both run. All figures
// of one n come from the same run, so their ratios are comparable on a noisy machine.
//
// Usage: order_search_benchmark [--min-targets 3] [--max-targets 12] [--seeds 3] [--first-seed 1] [--grid 5]
//        [--rotations 61] [--spheres 0] [--exhaustive-up-to 5] [--exact-up-to 8] [--beam-width 1024] [--threads 2]
//        [--merge-states-from 10]
#include "needleplan/plan/RandomProblem.h"
#include "needleplan/search/MultiTargetSearch.h"
#include "needleplan/solver/ProblemSolver.h"
#include "needleplan/search/AnalyticArcValidator.h"
#include "support/ProgramArguments.h"

#include <boost/program_options.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

using namespace needleplan;
namespace po = boost::program_options;

namespace
{
    struct Options
    {
        std::size_t minTargets{3}, maxTargets{12};
        unsigned firstSeed{1}, seeds{3}, grid{5}, rotations{61}, beamWidth{1024}, threads{2};
        std::size_t spheres{0}, exhaustiveUpTo{5}, exactUpTo{8};
        std::size_t mergeStatesFrom{SearchSettings().mergeStatesFrom};
    };

    struct Run
    {
        double seconds{std::numeric_limits<double>::quiet_NaN()};
        double damage{std::numeric_limits<double>::infinity()};
        bool ran{false};
    };

    Run solve(const Problem &problem, OrderSearch mode, const Options &options)
    {
        const AnalyticArcValidator validator(problem.ports.z, problem.tissue, problem.spheres, problem.radius);
        SearchSettings settings = settingsFor(problem, options.threads);
        settings.orderSearch = mode;
        settings.beamWidth = options.beamWidth;
        settings.mergeStatesFrom = options.mergeStatesFrom;
        const MultiTargetSearch search(problem.radius, problem.targets, &validator, settings);
        const auto start = std::chrono::steady_clock::now();
        const SearchResult result = search.run(problem.ports);
        Run run;
        run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        run.damage = result.best ? result.best->damage() : std::numeric_limits<double>::infinity();
        run.ran = true;
        return run;
    }

    double median(std::vector<double> values)
    {
        if (values.empty())
            return std::numeric_limits<double>::quiet_NaN();
        std::sort(values.begin(), values.end());
        const std::size_t m = values.size() / 2;
        return values.size() % 2 == 1 ? values[m] : 0.5 * (values[m - 1] + values[m]);
    }

    std::string cell(double value, const char *format)
    {
        if (!std::isfinite(value))
            return "-";
        char text[64];
        std::snprintf(text, sizeof text, format, value);
        return text;
    }

    Options parse(int argc, char **argv)
    {
        Options o;
        po::options_description description("order_search_benchmark options");
        po::options_description_easy_init add = description.add_options();
        add("help", "this text");
        add("min-targets", po::value(&o.minTargets)->default_value(3));
        add("max-targets", po::value(&o.maxTargets)->default_value(12));
        add("seeds", po::value(&o.seeds)->default_value(3));
        add("first-seed", po::value(&o.firstSeed)->default_value(1), "seeds first-seed ... first-seed + seeds - 1");
        add("grid", po::value(&o.grid)->default_value(5), "ports per side");
        add("rotations", po::value(&o.rotations)->default_value(61));
        add("spheres", po::value(&o.spheres)->default_value(0));
        add("exhaustive-up-to", po::value(&o.exhaustiveUpTo)->default_value(5));
        add("exact-up-to", po::value(&o.exactUpTo)->default_value(8));
        add("beam-width", po::value(&o.beamWidth)->default_value(1024));
        add("merge-states-from", po::value(&o.mergeStatesFrom)->default_value(o.mergeStatesFrom),
            "branch and bound merges chains by state from this many targets on (SearchSettings)");
        add("threads", po::value(&o.threads)->default_value(2));
        po::variables_map vm;
        po::store(po::parse_command_line(argc, argv, description), vm);
        po::notify(vm);
        if (vm.count("help"))
        {
            std::cout << description;
            std::exit(0);
        }
        if (o.grid < 1 || o.seeds < 1 || o.firstSeed < 1)
            throw po::error("--grid, --seeds and --first-seed must be at least 1");
        return o;
    }
}  // namespace

static int run(int argc, char **argv)
{
    const Options options = parse(argc, argv);
    std::printf(
        "order search scaling: %u seeds per n from seed %u, %ux%u ports, %u rotations, %zu spheres, beam width %u, "
        "%u threads\n(times are medians in seconds; damage is the median best; gap = beam / exact - 1)\n\n",
        options.seeds, options.firstSeed, options.grid, options.grid, options.rotations, options.spheres,
        options.beamWidth, options.threads);
    std::printf("| n | exhaustive s | branch & bound s | beam s | B&B / exhaustive | beam / B&B | damage (exact) | "
                "damage (beam) | gap median | gap max | beam optimal |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (std::size_t n = options.minTargets; n <= options.maxTargets; ++n)
    {
        std::vector<double> exhaustiveTimes, exactTimes, beamTimes, exactDamages, beamDamages, gaps;
        std::vector<double> exactOverExhaustive, beamOverExact;
        unsigned optimal = 0, compared = 0;
        for (unsigned s = options.firstSeed; s < options.firstSeed + options.seeds; ++s)
        {
            RandomProblemSpec spec;
            spec.targets = n;
            spec.spheres = options.spheres;
            spec.seed = 1000 * n + s;
            spec.ports.nx = spec.ports.ny = options.grid;
            spec.rotationSamples = options.rotations;
            const Problem problem = randomProblem(spec);
            const Run beam = solve(problem, OrderSearch::Beam, options);
            beamTimes.push_back(beam.seconds);
            beamDamages.push_back(beam.damage);
            if (n <= options.exactUpTo)
            {
                const Run exact = solve(problem, OrderSearch::BranchAndBound, options);
                exactTimes.push_back(exact.seconds);
                exactDamages.push_back(exact.damage);
                beamOverExact.push_back(beam.seconds / exact.seconds);
                if (std::isfinite(exact.damage))
                {
                    ++compared;
                    gaps.push_back(beam.damage / exact.damage - 1.0);
                    optimal += beam.damage == exact.damage ? 1 : 0;
                }
                if (n <= options.exhaustiveUpTo)
                {
                    const Run all = solve(problem, OrderSearch::Exhaustive, options);
                    exhaustiveTimes.push_back(all.seconds);
                    exactOverExhaustive.push_back(exact.seconds / all.seconds);
                    if (all.damage != exact.damage)
                        std::printf("MISMATCH n=%zu seed=%u: exhaustive %.17g, branch and bound %.17g\n", n, s,
                                    all.damage, exact.damage);
                }
            }
        }
        const double gapMax = gaps.empty() ? std::numeric_limits<double>::quiet_NaN()
                                           : *std::max_element(gaps.begin(), gaps.end());
        std::printf("| %zu | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", n,
                    cell(median(exhaustiveTimes), "%.3f").c_str(), cell(median(exactTimes), "%.3f").c_str(),
                    cell(median(beamTimes), "%.3f").c_str(), cell(median(exactOverExhaustive), "%.3f").c_str(),
                    cell(median(beamOverExact), "%.3f").c_str(), cell(median(exactDamages), "%.4f").c_str(),
                    cell(median(beamDamages), "%.4f").c_str(), cell(100.0 * median(gaps), "%.2f%%").c_str(),
                    cell(100.0 * gapMax, "%.2f%%").c_str(),
                    compared > 0 ? (std::to_string(optimal) + "/" + std::to_string(compared)).c_str() : "-");
        std::fflush(stdout);
    }
    return 0;
}

int main(int argc, char **argv)
{
    return benchmark_support::guardedMain("order_search_benchmark", argc, argv, run);
}
