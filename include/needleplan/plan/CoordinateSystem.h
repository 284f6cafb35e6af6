#ifndef NEEDLEPLAN_PLAN_COORDINATE_SYSTEM_H
#define NEEDLEPLAN_PLAN_COORDINATE_SYSTEM_H

#include <Eigen/Core>

#include <optional>
#include <string>

namespace needleplan
{
    /** \brief A patient coordinate system of Slicer: RAS (x right, y anterior, z superior),
        Slicer's world frame, or LPS (x left, y posterior, z superior), DICOM's. LPS is RAS with
        x and y negated. */
    enum class CoordinateSystem
    {
        RAS,
        LPS
    };

    /** \brief "RAS" or "LPS", as markups files spell them. */
    const char *toString(CoordinateSystem frame);

    /** \brief \e p, given in \e from, expressed in \e to (x and y negated when they differ, which
        is exact: a round trip gives back the same bits). */
    Eigen::Vector3d convertCoordinates(const Eigen::Vector3d &p, CoordinateSystem from, CoordinateSystem to);

    /** \brief The coordinate system \e text declares as 3D Slicer writes it into a model file's
        header ("SPACE=RAS" or "SPACE=LPS" anywhere in it; RAS first, as Slicer reads it), or none. */
    std::optional<CoordinateSystem> declaredCoordinateSystem(const std::string &text);

    /** \brief The tag 3D Slicer writes into a model file's header for \e frame: "SPACE=RAS" or
        "SPACE=LPS". */
    std::string coordinateSystemTag(CoordinateSystem frame);
}  // namespace needleplan

#endif
