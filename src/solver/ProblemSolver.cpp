#include "needleplan/solver/ProblemSolver.h"

#include "needleplan/search/CombinedArcValidator.h"
#include "needleplan/validity/AnalyticArcValidator.h"
#include "needleplan/validity/FclArcValidator.h"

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

    double collisionTolerance(const Problem &problem)
    {
        return problem.collisionTolerance > 0.0 ? problem.collisionTolerance : 1e-3 * problem.radius;
    }

    std::shared_ptr<const ArcValidator> makeArcValidator(const Problem &problem)
    {
        const double needleRadius = 0.5 * problem.needleDiameter;
        std::vector<Sphere> spheres = problem.spheres;
        for (Sphere &s : spheres)
            s.radius += needleRadius;  // the centre line must clear the sphere grown by the needle
        auto exact = std::make_shared<AnalyticArcValidator>(problem.ports.z, problem.tissue, spheres, problem.radius);
        if (problem.boxes.empty() && problem.meshes.empty())
            return exact;
        std::vector<TriangleMesh> meshes;
        for (const MeshObstacle &m : problem.meshes)
            meshes.push_back(m.mesh);
        auto environment = std::make_shared<ObstacleEnvironment>(std::vector<Sphere>{}, problem.boxes, std::move(meshes));
        auto fcl = std::make_shared<FclArcValidator>(environment, needleRadius, collisionTolerance(problem));
        return std::make_shared<CombinedArcValidator>(std::vector<std::shared_ptr<const ArcValidator>>{exact, fcl});
    }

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
        const std::shared_ptr<const ArcValidator> validator = makeArcValidator(problem);
        SearchSettings settings = settingsFor(problem, threads);
        settings.progress = std::move(progress);
        const MultiTargetSearch search(problem.radius, problem.targets, validator.get(), settings);

        Solution solution;
        solution.search = search.run(problem.ports);
        solution.plan = solution.search.best ? Plan::fromChain(*solution.search.best)
                                             : Plan::infeasible(infeasibilityReason(problem));
        solution.flexibleBaseline = independentFlexibleInsertions(problem.radius, problem.targets, problem.ports,
                                                                  problem.rotationSamples, validator.get());
        solution.straightBaseline = independentStraightInsertions(problem.targets, problem.ports, validator.get());
        return solution;
    }
}  // namespace needleplan
