#ifndef NEEDLEPLAN_SEARCH_ANALYTIC_ARC_VALIDATOR_H
#define NEEDLEPLAN_SEARCH_ANALYTIC_ARC_VALIDATOR_H

#include "needleplan/geometry/Shapes.h"
#include "needleplan/search/ArcValidator.h"

#include <optional>
#include <vector>

namespace needleplan
{
    /** \brief Exact, closed-form validity of arcs and segments: the path stays on the tissue
        side of the skin plane z = skinZ, inside the optional tissue box (its boundary counts as
        inside) and clear of every sphere (touching counts as a collision). */
    class AnalyticArcValidator : public ArcValidator
    {
    public:
        /** \brief A validator for the given skin, tissue box and spheres; \e radius (the
            needle's R) scales the round-off tolerance of the containment tests. */
        AnalyticArcValidator(double skinZ, std::optional<AlignedBox> tissue, std::vector<Sphere> spheres,
                             double radius);

        bool isArcValid(const Arc &arc) const override;
        bool isSegmentValid(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const override;
        /** \brief True: every check is a closed form. */
        bool isCheap() const override
        {
            return true;
        }

    private:
        double skinZ_;
        std::optional<AlignedBox> tissue_;
        std::vector<Sphere> spheres_;
        double tolerance_;
    };
}  // namespace needleplan

#endif
