#ifndef NEEDLEPLAN_PLAN_RANDOM_PROBLEM_H
#define NEEDLEPLAN_PLAN_RANDOM_PROBLEM_H

#include "needleplan/plan/Problem.h"

#include <cstddef>
#include <cstdint>

namespace needleplan
{
    /** \brief What a seeded random problem looks like (the defaults are the paper's Example 1
        setting: R = 1.5, a 1 x 1 x 2 tissue box, targets 1.2 to 1.8 deep). */
    struct RandomProblemSpec
    {
        /** \brief Number of targets. */
        std::size_t targets{3};
        /** \brief Number of spherical obstacles. */
        std::size_t spheres{0};
        /** \brief The seed: the same spec and seed give the same problem on every platform. */
        std::uint64_t seed{1};
        /** \brief Radius of curvature R. */
        double radius{1.5};
        /** \brief The tissue box. */
        AlignedBox tissue{{0.0, 0.0, 0.0}, {1.0, 1.0, 2.0}};
        /** \brief The box targets are drawn from (uniformly). */
        AlignedBox targetRegion{{0.1, 0.1, 1.2}, {0.9, 0.9, 1.8}};
        /** \brief Least distance between two targets, and between a target and a sphere. */
        double separation{0.05};
        /** \brief Range of sphere radii. */
        double sphereRadiusMin{0.03}, sphereRadiusMax{0.08};
        /** \brief Depth range of sphere centres. */
        double sphereDepthMin{0.4}, sphereDepthMax{1.6};
        /** \brief The candidate ports (the whole top face by default). */
        PortGrid ports{0.0, 1.0, 0.0, 1.0, 0.0, 11, 11};
        /** \brief First arcs per port and order. */
        unsigned rotationSamples{91};
    };

    /** \brief A reproducible random problem: targets drawn uniformly from the target region at
        least the separation apart, and spheres clear of every target by the separation. The
        generator is a 64-bit Mersenne twister with its own mapping to [0, 1), so a seed gives
        the same problem with any standard library. */
    Problem randomProblem(const RandomProblemSpec &spec);
}  // namespace needleplan

#endif
