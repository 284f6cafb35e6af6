// Times the paper's Example 1 with intermediate turns (search.intermediate_turns, default 1) on an
// n x n grid of ports over its port rectangle (default 11; 41 is the full map), with the automatic
// order search (branch and bound) and the exhaustive one, each with the curvature-aware cuts on
// and off (SearchSettings::curvatureBounds) in one run, and prints the times, their ratios and
// the answers (which must be equal: a mismatch is printed). 2 threads.
// Usage: intermediate_turns_benchmark [--grid 11] [--turns 1] [--threads 2] [--exhaustive 1]
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/plan/ProblemValidation.h"
#include "needleplan/search/AnalyticArcValidator.h"
#include "needleplan/search/MultiTargetSearch.h"
#include "needleplan/search/SearchSettingsFor.h"
#include "support/ProgramArguments.h"
#include "support/TimedSearch.h"

#include <boost/program_options.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>

using namespace needleplan;
namespace po = boost::program_options;

namespace
{
    struct Options
    {
        unsigned grid{11}, turns{1}, threads{2};
        bool exhaustive{true};
    };

    using Run = benchmark_support::TimedSearch;

    Run solve(const Problem &problem, OrderSearch mode, bool curvatureBounds, unsigned threads)
    {
        SearchSettings settings = settingsFor(problem, threads);
        settings.orderSearch = mode;
        settings.curvatureBounds = curvatureBounds;
        return benchmark_support::timedSearch(problem, settings);
    }

    double damageOf(const Run &run)
    {
        return run.result.best ? run.result.best->damage() : -1.0;
    }

    void compare(const char *name, const Problem &problem, OrderSearch mode, const Options &options)
    {
        const Run on = solve(problem, mode, true, options.threads);
        const Run off = solve(problem, mode, false, options.threads);
        std::printf("| %s | %.3f | %.3f | %.2fx | %.6f |\n", name, on.seconds, off.seconds, off.seconds / on.seconds,
                    damageOf(on));
        if (damageOf(on) != damageOf(off) || on.result.maps.minimum != off.result.maps.minimum)
            std::printf("MISMATCH (%s): with the cuts %.17g, without %.17g, or the maps differ\n", name,
                        damageOf(on), damageOf(off));
    }
}  // namespace

static int run(int argc, char **argv)
{
    Options options;
    po::options_description description("intermediate_turns_benchmark options");
    description.add_options()("help", "this text")("grid", po::value(&options.grid)->default_value(11))(
        "turns", po::value(&options.turns)->default_value(1))("threads", po::value(&options.threads)->default_value(2))(
        "exhaustive", po::value(&options.exhaustive)->default_value(true), "also time the exhaustive order search");
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, description), vm);
    po::notify(vm);
    if (vm.count("help"))
    {
        std::cout << description;
        return 0;
    }
    Problem problem = readProblemFile(NEEDLEPLAN_EXAMPLE1);
    problem.ports.nx = problem.ports.ny = options.grid;
    problem.intermediateTurns = options.turns;
    validateProblem(problem);  // the grid and the turns as a problem file would have them
    std::printf("Example 1, %u x %u ports, up to %u intermediate turns per target, %u threads\n\n", options.grid,
                options.grid, options.turns, options.threads);
    std::printf("| order search | with the cuts s | without s | speed-up | least damage |\n|---|---|---|---|---|\n");
    compare("branch and bound", problem, OrderSearch::BranchAndBound, options);
    if (options.exhaustive)
        compare("exhaustive", problem, OrderSearch::Exhaustive, options);
    return 0;
}

int main(int argc, char **argv)
{
    return benchmark_support::guardedMain("intermediate_turns_benchmark", argc, argv, run);
}
