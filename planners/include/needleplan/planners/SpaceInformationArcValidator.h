#ifndef NEEDLEPLAN_PLANNERS_SPACE_INFORMATION_ARC_VALIDATOR_H
#define NEEDLEPLAN_PLANNERS_SPACE_INFORMATION_ARC_VALIDATOR_H

#include "needleplan/search/ArcValidator.h"
#include "needleplan/search/AnalyticArcValidator.h"

#include <ompl/base/SpaceInformation.h>

#include <memory>

namespace needleplan
{
    /** \brief The search's arc check through an OMPL SpaceInformation, so the multi-target
        planner honours whatever validity checker a user sets.

        The state space's position bounds (the tissue box) and the skin plane are checked
        exactly; the SpaceInformation's state validity checker, which is opaque, is asked at tip
        states along the arc no farther apart than the space's longest valid segment length,
        ends included (as OMPL's DiscreteMotionValidator does along straight motions). When the
        SpaceInformation's motion validator is an ArcMotionValidator, its arc check is used
        instead of that sampling. The checker is called from the search's worker threads, so it
        must be thread-safe when the planner runs with more than one thread. */
    class SpaceInformationArcValidator : public ArcValidator
    {
    public:
        /** \brief Checks against \e si (whose space must be a NeedleStateSpace) and the skin
            plane z = \e skinZ (-infinity for none). */
        SpaceInformationArcValidator(ompl::base::SpaceInformationPtr si, double skinZ);

        bool isArcValid(const Arc &arc) const override;
        bool isSegmentValid(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const override;

    private:
        ompl::base::SpaceInformationPtr si_;
        AnalyticArcValidator exact_;
        std::shared_ptr<const ArcValidator> arcs_;
        double spacing_;
    };
}  // namespace needleplan

#endif
