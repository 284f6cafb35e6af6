#include "needleplan/plan/SlicerMarkups.h"

#include "StrictJson.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace needleplan
{
    namespace
    {
        using nlohmann::json;
        using ordered = nlohmann::ordered_json;

        /** The schema id Slicer 5 writes (it kept "master" in the URL for older Slicers). */
        const char *const kMarkupsSchema = "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/"
                                           "Markups/Resources/Schema/markups-schema-v1.0.3.json#";

        using detail::printable;

        std::string quotedText(const std::string &text)
        {
            return "\"" + printable(text) + "\"";
        }

        /** A value of the document with its path, for errors that name the field. */
        class Field
        {
        public:
            Field(const json &value, std::string path, const std::string &origin)
              : value_(value), path_(std::move(path)), origin_(origin)
            {
            }

            [[noreturn]] void fail(const std::string &what) const
            {
                throw MarkupsError(origin_ + ": field '" + printable(path_) + "': " + what);
            }

            const std::string &path() const
            {
                return path_;
            }

            bool has(const char *key) const
            {
                return value_.contains(key);
            }

            Field at(const char *key, const char *why = nullptr) const
            {
                if (!value_.contains(key))
                    throw MarkupsError(origin_ + ": missing field '" + child(key) + "'" +
                                       (why ? std::string(" (") + why + ")" : std::string()));
                return {value_.at(key), child(key), origin_};
            }

            Field at(std::size_t index) const
            {
                return {value_.at(index), path_ + "[" + std::to_string(index) + "]", origin_};
            }

            const Field &object() const
            {
                if (!value_.is_object())
                    fail("must be an object");
                return *this;
            }

            bool isArray() const
            {
                return value_.is_array();
            }

            std::size_t arraySize() const
            {
                if (!value_.is_array())
                    fail("must be an array");
                return value_.size();
            }

            std::string string() const
            {
                if (!value_.is_string())
                    fail("must be a string");
                return value_.get<std::string>();
            }

            double number() const
            {
                if (!value_.is_number())
                    fail("must be a number");
                const double v = value_.get<double>();
                if (!std::isfinite(v))  // the parser refuses an overflow; kept for a hand-built document
                    fail("must be a finite number");
                return v;
            }

            Eigen::Vector3d point() const
            {
                if (!value_.is_array() || value_.size() != 3)
                    fail("must be 3 numbers [x, y, z]" +
                         std::string(value_.is_array() ? ", not " + std::to_string(value_.size()) : ""));
                return {at(std::size_t(0)).number(), at(std::size_t(1)).number(), at(std::size_t(2)).number()};
            }

        private:
            std::string child(const std::string &key) const
            {
                return path_.empty() ? key : path_ + "." + key;
            }

            const json &value_;
            std::string path_;
            const std::string &origin_;
        };

        json parseDocument(const std::string &text, const std::string &origin)
        {
            try
            {
                return detail::parseStrictJson(text);
            }
            catch (const detail::StrictJsonError &e)
            {
                throw MarkupsError(origin + ": " + e.what());
            }
        }

        /** True if \e text ends in a run of at least one decimal digit, which is taken off. */
        bool takeDigits(std::string &text)
        {
            const std::size_t end = text.size();
            while (!text.empty() && text.back() >= '0' && text.back() <= '9')
                text.pop_back();
            return text.size() < end;
        }

        /** True if \e text ends in \e suffix, which is taken off. */
        bool takeSuffix(std::string &text, const std::string &suffix)
        {
            if (text.size() < suffix.size() || text.compare(text.size() - suffix.size(), suffix.size(), suffix) != 0)
                return false;
            text.resize(text.size() - suffix.size());
            return true;
        }

        /** Slicer's test (vtkMRMLMarkupsJsonStorageNode): any 1.x.y schema, case-insensitively,
            "...markups-schema-v1.x.y.json" with any '#' after it. Read from the end, not by
            std::regex, whose matcher recurses once per character (a long id overflowed the stack). */
        bool isMarkupsSchemaV1(std::string id)
        {
            std::transform(id.begin(), id.end(), id.begin(),
                           [](unsigned char c) { return char(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c); });
            while (!id.empty() && id.back() == '#')
                id.pop_back();
            return takeSuffix(id, ".json") && takeDigits(id) && takeSuffix(id, ".") && takeDigits(id) &&
                   takeSuffix(id, "markups-schema-v1.");
        }

        void checkSchema(const Field &root)
        {
            const Field schema = root.at("@schema", "a Slicer markups file names its schema");
            const std::string id = schema.string();
            if (!isMarkupsSchemaV1(id))
                schema.fail("is " + quotedText(id) + ", not a Slicer markups schema 1.x.y (" + kMarkupsSchema + ")");
        }

        void checkType(const Field &markup)
        {
            const Field type = markup.at("type");
            const std::string name = type.string();
            // Plane and ROI have control points too, but they are handles that construct the
            // shape, not places the user marked.
            for (const char *accepted : {"Fiducial", "Line", "Angle", "Curve", "ClosedCurve"})
                if (name == accepted)
                    return;
            type.fail("is " + quotedText(name) +
                      "; needleplan reads the points of a Fiducial (point list), Line, Angle, Curve or ClosedCurve");
        }

        CoordinateSystem readFrame(const Field &markup)
        {
            if (!markup.has("coordinateSystem"))
                return CoordinateSystem::LPS;  // the schema's default, and what Slicer assumes
            const Field f = markup.at("coordinateSystem");
            const std::string name = f.string();
            if (name == "RAS")
                return CoordinateSystem::RAS;
            if (name == "LPS")
                return CoordinateSystem::LPS;
            f.fail("must be \"RAS\" or \"LPS\", not " + quotedText(name));
        }

        /** Units as a string ("mm") or as a coded entry of three strings, as the schema has it
            (["mm", "UCUM", "millimeter"]: code, coding scheme, meaning). */
        void checkUnits(const Field &markup)
        {
            if (!markup.has("coordinateUnits"))
                return;  // Slicer's default, mm
            const Field f = markup.at("coordinateUnits");
            std::string unit;
            if (f.isArray())
            {
                if (f.arraySize() != 3)
                    f.fail("must be \"mm\" or a coded entry of 3 strings [\"mm\", \"UCUM\", \"millimeter\"]");
                for (std::size_t k = 1; k < 3; ++k)
                    f.at(k).string();  // a string, as the schema says
                unit = f.at(std::size_t(0)).string();
            }
            else
                unit = f.string();
            if (unit != "mm")
                f.fail("must be \"mm\" (needleplan's unit), not " + quotedText(unit));
        }

        MarkupsPoint readPoint(const Field &cp, CoordinateSystem fileFrame, CoordinateSystem problemFrame)
        {
            cp.object();
            if (cp.has("positionStatus"))
            {
                // A point of a fixed-size list not placed yet ("undefined") or being placed
                // ("preview") has no position to plan for; skipping it would renumber the rest.
                const Field status = cp.at("positionStatus");
                const std::string s = status.string();
                if (s != "defined")
                    status.fail("is " + quotedText(s) + ", not \"defined\" (place the point in Slicer or delete it)");
            }
            MarkupsPoint point;
            point.position = convertCoordinates(cp.at("position").point(), fileFrame, problemFrame);
            if (!cp.has("label"))
                cp.at("label", "every point needs a label");
            const Field label = cp.at("label");
            point.label = label.string();
            if (point.label.empty())
                label.fail("is empty; every point needs a label");
            return point;
        }

        std::vector<MarkupsPoint> readDocument(const json &document, CoordinateSystem problemFrame,
                                               const std::string &origin)
        {
            const Field root(document, "", origin);
            if (!document.is_object())
                throw MarkupsError(origin + ": the document must be an object");
            checkSchema(root);
            const Field markups = root.at("markups");
            const std::size_t count = markups.arraySize();
            if (count == 0)
                markups.fail("has no markups");
            if (count > 1)
                markups.fail("has " + std::to_string(count) +
                             " markups; needleplan reads a file with one, as Slicer writes it");
            const Field markup = markups.at(std::size_t(0));
            markup.object();
            checkType(markup);
            const CoordinateSystem fileFrame = readFrame(markup);
            checkUnits(markup);
            const Field cps = markup.at("controlPoints", "a markups file with no points");
            const std::size_t n = cps.arraySize();
            if (n == 0)
                cps.fail("a markups file with no points");
            std::vector<MarkupsPoint> points;
            std::map<std::string, std::size_t> firstWithLabel;
            for (std::size_t i = 0; i < n; ++i)
            {
                const Field cp = cps.at(i);
                points.push_back(readPoint(cp, fileFrame, problemFrame));
                const auto [it, fresh] = firstWithLabel.emplace(points.back().label, i);
                if (!fresh)  // selecting by label, and the plan's names, need unique labels
                    cp.at("label").fail(quotedText(points.back().label) + " is also the label of controlPoints[" +
                                        std::to_string(it->second) + "]");
            }
            return points;
        }

        std::string labelList(const std::vector<MarkupsPoint> &points)
        {
            constexpr std::size_t kShown = 20;  // keeps the message one readable line
            std::string list;
            for (std::size_t i = 0; i < points.size() && i < kShown; ++i)
                list += (i ? ", " : "") + printable(points[i].label);
            if (points.size() > kShown)
                list += ", ... (" + std::to_string(points.size()) + " points)";
            return list;
        }

        // ------------------------------------------------------------------ writing

        double finite(double v)
        {
            if (!std::isfinite(v))
                throw std::invalid_argument("markups: a control point position is not finite");
            return v;
        }

        /** Slicer's default control point orientation (identity in RAS), as it writes it: in LPS
            the first two rows negated, which makes -0.0 entries. */
        ordered orientation(CoordinateSystem frame)
        {
            if (frame == CoordinateSystem::RAS)
                return ordered::array({1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0});
            return ordered::array({-1.0, -0.0, -0.0, -0.0, -1.0, -0.0, 0.0, 0.0, 1.0});
        }

        ordered controlPoint(std::size_t number, const std::string &label, const Eigen::Vector3d &p,
                             CoordinateSystem frame)
        {
            // Keys in Slicer's order (vtkMRMLMarkupsJsonStorageNode::WriteControlPoints). The
            // points are locked: they are the plan's result, not handles to drag.
            ordered cp;
            cp["id"] = std::to_string(number);
            cp["label"] = label;
            cp["description"] = "";
            cp["associatedNodeID"] = "";
            cp["position"] = ordered::array({finite(p.x()), finite(p.y()), finite(p.z())});
            cp["orientation"] = orientation(frame);
            cp["selected"] = true;
            cp["locked"] = true;
            cp["visibility"] = true;
            cp["positionStatus"] = "defined";
            return cp;
        }

        /** The display block in Slicer 5's key order, with its defaults except the colour and
            which labels are shown. */
        ordered display(const ordered &colour, bool pointLabels, double glyphScale)
        {
            ordered d;
            d["visibility"] = true;
            d["opacity"] = 1.0;
            d["color"] = colour;
            d["selectedColor"] = colour;  // drawn while every point is selected, Slicer's default state
            d["activeColor"] = ordered::array({0.4, 1.0, 0.0});
            d["propertiesLabelVisibility"] = !pointLabels;
            d["pointLabelsVisibility"] = pointLabels;
            d["textScale"] = 3.0;
            d["glyphType"] = "Sphere3D";
            d["glyphScale"] = glyphScale;
            d["glyphSize"] = 5.0;
            d["useGlyphScale"] = true;
            d["sliceProjection"] = false;
            d["sliceProjectionUseFiducialColor"] = true;
            d["sliceProjectionOutlinedBehindSlicePlane"] = false;
            d["sliceProjectionColor"] = ordered::array({1.0, 1.0, 1.0});
            d["sliceProjectionOpacity"] = 0.6;
            d["lineThickness"] = 0.2;
            d["lineColorFadingStart"] = 1.0;
            d["lineColorFadingEnd"] = 10.0;
            d["lineColorFadingSaturation"] = 1.0;
            d["lineColorFadingHueOffset"] = 0.0;
            d["handlesInteractive"] = false;
            d["translationHandleVisibility"] = true;
            d["rotationHandleVisibility"] = true;
            d["scaleHandleVisibility"] = true;
            d["interactionHandleScale"] = 3.0;
            d["snapMode"] = "toVisibleSurface";
            return d;
        }

        /** One markup's members before its control points, in Slicer's order. */
        ordered markupHeader(const char *type, const std::string &name, CoordinateSystem frame, std::size_t points)
        {
            ordered m;
            m["type"] = type;
            m["name"] = name;
            m["coordinateSystem"] = toString(frame);
            m["coordinateUnits"] = "mm";
            m["locked"] = true;
            m["fixedNumberOfControlPoints"] = false;
            m["labelFormat"] = "%N-%d";
            m["lastUsedControlPointNumber"] = points;
            return m;
        }

        /** Pretty-prints as Slicer does: 4-space indents, arrays of numbers or strings on one
            line ("position": [x, y, z]). Scalars are nlohmann's dump, whose doubles round-trip. */
        void dumpSlicerStyle(const ordered &j, int depth, std::string &out)
        {
            const std::string indent(std::size_t(4 * (depth + 1)), ' '), close(std::size_t(4 * depth), ' ');
            if (j.is_object() && !j.empty())
            {
                out += "{\n";
                std::size_t i = 0;
                for (const auto &item : j.items())
                {
                    out += indent + ordered(item.key()).dump() + ": ";
                    dumpSlicerStyle(item.value(), depth + 1, out);
                    out += (++i < j.size() ? ",\n" : "\n");
                }
                out += close + "}";
                return;
            }
            const bool flat = j.is_array() && std::all_of(j.begin(), j.end(), [](const ordered &e) {
                                  return e.is_primitive();
                              });
            if (j.is_array() && !flat)
            {
                out += "[\n";
                for (std::size_t i = 0; i < j.size(); ++i)
                {
                    out += indent;
                    dumpSlicerStyle(j[i], depth + 1, out);
                    out += (i + 1 < j.size() ? ",\n" : "\n");
                }
                out += close + "]";
                return;
            }
            if (j.is_array())
            {
                out += "[";
                for (std::size_t i = 0; i < j.size(); ++i)
                    out += (i ? ", " : "") + j[i].dump();
                out += "]";
                return;
            }
            out += j.dump();
        }

        std::string document(ordered markup)
        {
            ordered doc;
            doc["@schema"] = kMarkupsSchema;
            doc["markups"] = ordered::array({std::move(markup)});
            std::string out;
            dumpSlicerStyle(doc, 0, out);
            return out + "\n";
        }

        void writeText(const std::string &path, const std::string &text)
        {
            std::ofstream out(path, std::ios::binary);
            if (!out || !(out << text) || !out.flush())
                throw std::runtime_error(path + ": cannot write the markups file");
        }
    }  // namespace

    std::vector<MarkupsPoint> parseMarkupsPoints(const std::string &text, CoordinateSystem problemFrame,
                                                 const std::string &origin)
    {
        const std::string where = "markups file '" + origin + "'";
        return readDocument(parseDocument(text, where), problemFrame, where);
    }

    std::vector<MarkupsPoint> readMarkupsPoints(const std::string &path, CoordinateSystem problemFrame)
    {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec))
            throw MarkupsError("markups file '" + path + "': does not exist or is not a file");
        std::ifstream in(path, std::ios::binary);
        std::ostringstream text;
        if (!in || !(text << in.rdbuf()))
            throw MarkupsError("markups file '" + path + "': cannot be read");
        return parseMarkupsPoints(text.str(), problemFrame, path);
    }

    std::vector<MarkupsPoint> selectMarkupsPoints(const std::vector<MarkupsPoint> &points,
                                                  const std::vector<MarkupsSelector> &selection,
                                                  const std::string &field, const std::string &origin)
    {
        std::vector<MarkupsPoint> chosen;
        std::map<std::size_t, std::size_t> selectedBy;  // point index -> selection entry
        for (std::size_t s = 0; s < selection.size(); ++s)
        {
            const std::string where = "field '" + printable(field) + "[" + std::to_string(s) + "]': ";
            std::size_t index = points.size();
            if (const auto *label = std::get_if<std::string>(&selection[s]))
            {
                for (std::size_t i = 0; i < points.size() && index == points.size(); ++i)
                    if (points[i].label == *label)
                        index = i;
                if (index == points.size())
                    throw MarkupsError(where + "unknown label " + quotedText(*label) + " (markups file '" + origin +
                                       "' has: " + labelList(points) + ")");
            }
            else
            {
                const std::size_t number = std::get<std::size_t>(selection[s]);
                if (number < 1 || number > points.size())
                    throw MarkupsError(where + "point number " + std::to_string(number) + " is not from 1 to " +
                                       std::to_string(points.size()) + " (markups file '" + origin + "' has " +
                                       std::to_string(points.size()) + " points)");
                index = number - 1;
            }
            const auto [it, fresh] = selectedBy.emplace(index, s);
            if (!fresh)
                throw MarkupsError(where + "selects point " + quotedText(points[index].label) + " again (as " +
                                   printable(field) + "[" + std::to_string(it->second) + "] does)");
            chosen.push_back(points[index]);
        }
        return chosen;
    }

    std::string markupsCurveJson(const std::vector<Eigen::Vector3d> &points, CoordinateSystem frame,
                                 const std::string &name)
    {
        if (points.size() < 2)
            throw std::invalid_argument("markups curve: needs at least 2 points");
        ordered markup = markupHeader("Curve", name, frame, points.size());
        // Not read by Slicer 5 from this file (it keeps the curve type in the .mrml scene, and
        // draws a spline through the control points); written for readers that honour it.
        markup["curveType"] = "linear";
        markup["controlPoints"] = ordered::array();
        for (std::size_t i = 0; i < points.size(); ++i)
            markup["controlPoints"].push_back(
              controlPoint(i + 1, name + "-" + std::to_string(i + 1), points[i], frame));
        markup["measurements"] = ordered::array();
        markup["display"] = display(ordered::array({1.0, 0.8, 0.0}), false, 1.0);
        return document(std::move(markup));
    }

    std::string markupsPointListJson(const std::vector<MarkupsPoint> &points, CoordinateSystem frame,
                                     const std::string &name)
    {
        if (points.empty())
            throw std::invalid_argument("markups point list: needs at least 1 point");
        std::set<std::string> labels;
        for (const MarkupsPoint &p : points)
            if (p.label.empty() || !labels.insert(p.label).second)
                throw std::invalid_argument("markups point list: label \"" + printable(p.label) +
                                            "\" is empty or repeated");
        ordered markup = markupHeader("Fiducial", name, frame, points.size());
        markup["controlPoints"] = ordered::array();
        for (std::size_t i = 0; i < points.size(); ++i)
            markup["controlPoints"].push_back(controlPoint(i + 1, points[i].label, points[i].position, frame));
        markup["measurements"] = ordered::array();
        markup["display"] = display(ordered::array({0.4, 1.0, 1.0}), true, 3.0);
        return document(std::move(markup));
    }

    void writeMarkupsCurve(const std::string &path, const std::vector<Eigen::Vector3d> &points,
                           CoordinateSystem frame, const std::string &name)
    {
        writeText(path, markupsCurveJson(points, frame, name));
    }

    void writeMarkupsPointList(const std::string &path, const std::vector<MarkupsPoint> &points, CoordinateSystem frame,
                               const std::string &name)
    {
        writeText(path, markupsPointListJson(points, frame, name));
    }
}  // namespace needleplan
