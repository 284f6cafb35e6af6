#include "needleplan/search/ProblemSolver.h"

#include "needleplan/validity/AnalyticArcValidator.h"

#include <sstream>

namespace needleplan
{
    namespace
    {
        /** One sentence saying why no plan exists, as specific as the data allow. */
        std::string infeasibilityReason(const Problem &problem)
        {
            // Later targets are reached from turning points, so only the first arc must span
            // port to target directly.
            for (const Eigen::Vector3d &target : problem.targets)
                for (std::size_t p = 0; p < problem.ports.size(); ++p)
                    if ((target - problem.ports.port(p)).norm() <= 2.0 * problem.radius)
                        return "no port and target order admits the insertion pattern: for every first arc some "
                               "target has no turning point, or every candidate path leaves the tissue or touches "
                               "an obstacle.";
            std::ostringstream out;
            out << "every target is farther than 2R = " << 2.0 * problem.radius
                << " from every port, so no first arc of the needle reaches any of them.";
            return out.str();
        }
    }  // namespace

    SearchSettings settingsFor(const Problem &problem, unsigned threads)
    {
        SearchSettings settings;
        settings.rotationSamples = problem.rotationSamples;
        settings.reachabilityFilter = problem.reachabilityFilter;
        settings.threads = threads;
        return settings;
    }

    Solution solveProblem(const Problem &problem, unsigned threads, std::function<void(std::size_t, std::size_t)> progress)
    {
        const AnalyticArcValidator validator(problem.ports.z, problem.tissue, problem.spheres, problem.radius);
        SearchSettings settings = settingsFor(problem, threads);
        settings.progress = std::move(progress);
        const MultiTargetSearch search(problem.radius, problem.targets, &validator, settings);

        Solution solution;
        solution.search = search.run(problem.ports);
        solution.plan = solution.search.best ? Plan::fromChain(*solution.search.best)
                                             : Plan::infeasible(infeasibilityReason(problem));
        solution.flexibleBaseline = independentFlexibleInsertions(problem.radius, problem.targets, problem.ports,
                                                                  problem.rotationSamples, &validator);
        solution.straightBaseline = independentStraightInsertions(problem.targets, problem.ports, &validator);
        return solution;
    }
}  // namespace needleplan
