#ifndef NEEDLEPLAN_PLAN_SLICER_MARKUPS_H
#define NEEDLEPLAN_PLAN_SLICER_MARKUPS_H

#include "needleplan/plan/CoordinateSystem.h"

#include <Eigen/Core>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

/** \file
    \brief 3D Slicer markups files (*.mrk.json, schema markups-schema-v1.0.3) in and out:
    control points read as targets, the needle path written as a curve and the port and targets
    as a point list. docs/format.md, "3D Slicer files", lists what is read and written. */

namespace needleplan
{
    /** \brief Raised for a markups file or a selection that cannot be used; what() is one line
        naming the file and the field. */
    class MarkupsError : public std::runtime_error
    {
    public:
        using std::runtime_error::runtime_error;
    };

    /** \brief A control point: its label and its position (in the frame asked for). */
    struct MarkupsPoint
    {
        std::string label;
        Eigen::Vector3d position;
    };

    /** \brief Reads every control point of a markups file, in file order, with its position
        converted from the file's coordinateSystem (LPS when missing, the schema's default) to
        \e problemFrame. The file must hold exactly one markup (as Slicer writes it) of type
        Fiducial (a point list), Line, Angle, Curve or ClosedCurve (Plane and ROI are refused:
        their control points are construction handles, not places), in mm, with at least one
        control point; every point must be placed (positionStatus "defined", the default), have
        a position of 3 finite numbers, and a non-empty label no other point has. Anything else
        throws MarkupsError("markups file 'PATH': field 'markups[0]....': ..."). */
    std::vector<MarkupsPoint> readMarkupsPoints(const std::string &path, CoordinateSystem problemFrame);

    /** \brief As readMarkupsPoints() on JSON text; \e origin names it in errors. */
    std::vector<MarkupsPoint> parseMarkupsPoints(const std::string &text, CoordinateSystem problemFrame,
                                                 const std::string &origin = "text");

    /** \brief One entry of a selection of control points: a label, or a point number counted
        from 1 in file order (as Slicer's control point table and needleplan's targets count). */
    using MarkupsSelector = std::variant<std::string, std::size_t>;

    /** \brief The points \e selection names, in the selection's order. Throws MarkupsError for
        an unknown label (`field 'FIELD[i]': unknown label "X" (markups file 'ORIGIN' has: a,
        b, c)`), a number out of range, or a point selected twice. \e field is where the
        selection came from (e.g. "targets.points"), \e origin the markups file. */
    std::vector<MarkupsPoint> selectMarkupsPoints(const std::vector<MarkupsPoint> &points,
                                                  const std::vector<MarkupsSelector> &selection,
                                                  const std::string &field, const std::string &origin);

    /** \brief A markups document (JSON text, as Slicer 5 writes it) holding one Curve through
        \e points, given in \e frame and written in it (coordinateSystem = \e frame), labelled
        "NAME-1", "NAME-2", ..., and named NAME (the name Slicer gives the node). The curve's
        curveType is written as "linear" so that readers honouring it draw the polyline through
        the points; Slicer 5 itself keeps the curve type
        in the scene (.mrml), not in this file, and draws a spline through the control points,
        which is why the caller passes densely resampled points (PathResampling.h). Throws
        std::invalid_argument for a non-finite position or fewer than 2 points. */
    std::string markupsCurveJson(const std::vector<Eigen::Vector3d> &points, CoordinateSystem frame,
                                 const std::string &name = "path");

    /** \brief A markups document (JSON text, as Slicer 5 writes it) holding one point list
        (type Fiducial) named \e name of \e points with their labels, given in \e frame and
        written in it. Throws std::invalid_argument for a non-finite position, no points, or an
        empty or repeated label (the reader refuses them). */
    std::string markupsPointListJson(const std::vector<MarkupsPoint> &points, CoordinateSystem frame,
                                     const std::string &name = "points");

    /** \brief Writes markupsCurveJson() to \e path; throws std::runtime_error if it cannot. */
    void writeMarkupsCurve(const std::string &path, const std::vector<Eigen::Vector3d> &points,
                           CoordinateSystem frame, const std::string &name = "path");

    /** \brief Writes markupsPointListJson() to \e path; throws std::runtime_error if it cannot. */
    void writeMarkupsPointList(const std::string &path, const std::vector<MarkupsPoint> &points, CoordinateSystem frame,
                               const std::string &name = "points");
}  // namespace needleplan

#endif
