#ifndef NEEDLEPLAN_SEARCH_COMBINED_ARC_VALIDATOR_H
#define NEEDLEPLAN_SEARCH_COMBINED_ARC_VALIDATOR_H

#include "needleplan/search/ArcValidator.h"

#include <memory>
#include <vector>

namespace needleplan
{
    /** \brief Allows an arc only if every one of its validators does (cheapest first is best:
        they are asked in order and the first refusal ends the check). */
    class CombinedArcValidator : public ArcValidator
    {
    public:
        /** \brief The conjunction of \e validators (none may be null). */
        explicit CombinedArcValidator(std::vector<std::shared_ptr<const ArcValidator>> validators)
          : validators_(std::move(validators))
        {
        }

        bool isArcValid(const Arc &arc) const override
        {
            for (const auto &v : validators_)
                if (!v->isArcValid(arc))
                    return false;
            return true;
        }
        bool isSegmentValid(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const override
        {
            for (const auto &v : validators_)
                if (!v->isSegmentValid(a, b))
                    return false;
            return true;
        }

        /** \brief True if every one of its validators is cheap. */
        bool isCheap() const override
        {
            for (const auto &v : validators_)
                if (!v->isCheap())
                    return false;
            return true;
        }

    private:
        std::vector<std::shared_ptr<const ArcValidator>> validators_;
    };
}  // namespace needleplan

#endif
