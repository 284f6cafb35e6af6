#include "needleplan/plan/RandomProblem.h"

#include <random>
#include <stdexcept>

namespace needleplan
{
    namespace
    {
        class Draw
        {
        public:
            explicit Draw(std::uint64_t seed) : engine_(seed)
            {
            }
            /** Uniform in [lo, hi): the top 53 bits of one draw, mapped exactly. */
            double uniform(double lo, double hi)
            {
                const double unit = double(engine_() >> 11) * 0x1.0p-53;
                return lo + (hi - lo) * unit;
            }
            Eigen::Vector3d inBox(const AlignedBox &box)
            {
                return {uniform(box.min.x(), box.max.x()), uniform(box.min.y(), box.max.y()),
                        uniform(box.min.z(), box.max.z())};
            }

        private:
            std::mt19937_64 engine_;
        };

        /** Draws stop after this many rejected candidates in a row: the spec is too crowded. */
        constexpr int kMaxRejections = 100000;
    }  // namespace

    Problem randomProblem(const RandomProblemSpec &spec)
    {
        Draw draw(spec.seed);
        Problem problem;
        problem.radius = spec.radius;
        problem.tissue = spec.tissue;
        problem.ports = spec.ports;
        problem.rotationSamples = spec.rotationSamples;
        for (int rejected = 0; problem.targets.size() < spec.targets; ++rejected)
        {
            if (rejected > kMaxRejections)
                throw std::invalid_argument("randomProblem: the target region cannot hold that many targets apart");
            const Eigen::Vector3d t = draw.inBox(spec.targetRegion);
            bool apart = true;
            for (const Eigen::Vector3d &u : problem.targets)
                apart = apart && (t - u).norm() >= spec.separation;
            if (apart)
            {
                problem.targets.push_back(t);
                rejected = 0;
            }
        }
        const AlignedBox sphereRegion{{spec.tissue.min.x(), spec.tissue.min.y(), spec.sphereDepthMin},
                                      {spec.tissue.max.x(), spec.tissue.max.y(), spec.sphereDepthMax}};
        for (int rejected = 0; problem.spheres.size() < spec.spheres; ++rejected)
        {
            if (rejected > kMaxRejections)
                throw std::invalid_argument("randomProblem: no room for that many spheres clear of the targets");
            Sphere sphere{draw.inBox(sphereRegion), draw.uniform(spec.sphereRadiusMin, spec.sphereRadiusMax)};
            bool clear = true;
            for (const Eigen::Vector3d &t : problem.targets)
                clear = clear && (t - sphere.center).norm() >= sphere.radius + spec.separation;
            if (clear)
            {
                problem.spheres.push_back(sphere);
                rejected = 0;
            }
        }
        return problem;
    }
}  // namespace needleplan
