#ifndef NEEDLEPLAN_SEARCH_ARC_VALIDATOR_H
#define NEEDLEPLAN_SEARCH_ARC_VALIDATOR_H

#include "needleplan/geometry/Arc.h"

#include <Eigen/Core>

namespace needleplan
{
    /** \brief How the search asks whether a piece of needle path is allowed. Implement it over
        any collision checker (analytic, FCL, an OMPL StateValidityChecker). */
    class ArcValidator
    {
    public:
        virtual ~ArcValidator() = default;

        /** \brief True if the whole arc is allowed. */
        virtual bool isArcValid(const Arc &arc) const = 0;
        /** \brief True if the straight segment from \e a to \e b is allowed (straight-needle baseline). */
        virtual bool isSegmentValid(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const = 0;
        /** \brief True if a check costs no more than a closed form (no mesh or OMPL queries):
            branch and bound may then check every partial chain it compares with others, and
            merge chains by state (SearchSettings::mergeStatesFrom). False unless a validator
            says otherwise. */
        virtual bool isCheap() const
        {
            return false;
        }
    };
}  // namespace needleplan

#endif
