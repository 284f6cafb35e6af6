#ifndef NEEDLEPLAN_SRC_GEOMETRY_ARC_DISTANCE_H
#define NEEDLEPLAN_SRC_GEOMETRY_ARC_DISTANCE_H

// Internal to the library: Arc::distanceTo() for many points from one arc. Not installed.

#include "needleplan/geometry/Arc.h"

namespace needleplan::detail
{
    /** Arc::distanceTo(p), the same double for every p, with what depends on the arc alone (its
        normal, its end, the sine and cosine of its angle) computed once. Whether the point's
        direction from the centre falls on the arc is decided from products where it is clear,
        by far more than round-off, and by distanceTo's own atan2 test where it is not: the
        bound of the remaining damage asks this for every target of every chain it ranks. */
    class ArcDistance
    {
    public:
        explicit ArcDistance(const Arc &arc);
        /** Arc::distanceTo(p). */
        double operator()(const Eigen::Vector3d &p) const;

    private:
        bool withinArc(double x, double y) const;

        const Arc *arc_;
        double cosAngle_, sinAngle_;
        Eigen::Vector3d normal_, start_, end_;
    };
}  // namespace needleplan::detail

#endif
