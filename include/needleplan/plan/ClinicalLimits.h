#ifndef NEEDLEPLAN_PLAN_CLINICAL_LIMITS_H
#define NEEDLEPLAN_PLAN_CLINICAL_LIMITS_H

#include <optional>

namespace needleplan
{
    /** \brief Clinical limits on a plan (the problem's optional "limits" object); each one
        unset means no limit. The search enforces them and the tests' replay checks them. */
    struct ClinicalLimits
    {
        /** \brief Largest forward angle of any one insertion, degrees (limits.max_arc_angle_deg). */
        std::optional<double> maxArcAngleDeg;
        /** \brief Largest angle between the insertion direction at the port and the skin's
            normal (+z), degrees (limits.max_entry_angle_deg). */
        std::optional<double> maxEntryAngleDeg;
        /** \brief Deepest point of the path below the skin plane (limits.max_depth). */
        std::optional<double> maxDepth;
        /** \brief Largest total inserted length, the tissue damage (limits.max_insertion_length). */
        std::optional<double> maxInsertionLength;
        /** \brief Most spin steps in the plan, spins back included (limits.max_spins). */
        std::optional<unsigned> maxSpins;
        /** \brief Least distance from the needle to any obstacle (limits.min_clearance). */
        std::optional<double> minClearance;

        /** \brief True if any limit is set. */
        bool any() const
        {
            return maxArcAngleDeg || maxEntryAngleDeg || maxDepth || maxInsertionLength || maxSpins || minClearance;
        }
    };
}  // namespace needleplan

#endif
