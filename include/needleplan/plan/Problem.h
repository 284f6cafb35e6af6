#ifndef NEEDLEPLAN_PLAN_PROBLEM_H
#define NEEDLEPLAN_PLAN_PROBLEM_H

#include "needleplan/geometry/Shapes.h"
#include "needleplan/plan/PortGrid.h"
#include "needleplan/plan/PublishedReference.h"

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace needleplan
{
    /** \brief A validated multi-target insertion problem (FORMATS.md, "Problem"). */
    struct Problem
    {
        /** \brief Radius of curvature R of the needle's arc. */
        double radius{1.0};
        /** \brief Targets, numbered from 1 in this order in plans. */
        std::vector<Eigen::Vector3d> targets;
        /** \brief Candidate ports on the skin. */
        PortGrid ports;
        /** \brief N12: first arcs tried per port and order. */
        unsigned rotationSamples{1};
        /** \brief Whether the reachability tori pre-filter is on (never changes a result). */
        bool reachabilityFilter{true};
        /** \brief Optional tissue box the whole path must stay inside. */
        std::optional<AlignedBox> tissue;
        /** \brief Spherical obstacles. */
        std::vector<Sphere> spheres;
        /** \brief Published values to print beside the result (optional, display only). */
        std::optional<PublishedReference> reference;
    };
}  // namespace needleplan

#endif
