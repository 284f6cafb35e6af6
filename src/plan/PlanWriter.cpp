#include "needleplan/plan/PlanWriter.h"

#include "needleplan/geometry/Angles.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace needleplan
{
    namespace
    {
        using json = nlohmann::ordered_json;

        double finite(double v, const char *what)
        {
            if (!std::isfinite(v))
                throw std::logic_error(std::string("internal error: non-finite ") + what + " in a plan");
            return v;
        }

        json vector(const Eigen::Vector3d &v, const char *what)
        {
            return json::array({finite(v.x(), what), finite(v.y(), what), finite(v.z(), what)});
        }

        json step(const PlanStep &s)
        {
            switch (s.action)
            {
                case PlanStep::Action::Insert:
                {
                    json j = {{"action", "insert"}, {"length", finite(s.value, "insert length")}};
                    if (s.curvature)
                        j["curvature"] = finite(*s.curvature, "insert curvature");
                    if (s.reachesTarget > 0)
                        j["reaches_target"] = s.reachesTarget;
                    return j;
                }
                case PlanStep::Action::Retract:
                {
                    json j = {{"action", "retract"}, {"length", finite(s.value, "retract length")}};
                    if (s.curvature)
                        j["curvature"] = finite(*s.curvature, "retract curvature");
                    return j;
                }
                case PlanStep::Action::Spin:
                    return {{"action", "spin"}, {"angle_deg", finite(toDegrees(s.value), "spin angle")}};
            }
            throw std::logic_error("internal error: unknown plan step");
        }

        /** One puncture's members, in the document's order: port, directions, order (then the
            target labels, when \e labels has them), steps and totals. */
        void writePuncture(json &doc, const Plan &plan, const std::vector<std::string> &labels)
        {
            doc["port"] = vector(plan.port, "port");
            doc["insertion_direction"] = vector(plan.insertionDirection, "insertion direction");
            doc["bevel_direction"] = vector(plan.bevelDirection, "bevel direction");
            doc["order"] = plan.order;
            if (!labels.empty())
                doc["target_labels"] = labels;
            doc["steps"] = json::array();
            for (const PlanStep &s : plan.steps)
                doc["steps"].push_back(step(s));
            doc["tissue_damage"] = finite(plan.tissueDamage, "tissue damage");
            doc["retraction_length"] = finite(plan.retractionLength, "retraction length");
            doc["turns"] = plan.turns;
        }

        /** One puncture's insertion of a several-punctures plan (its labels are the plan's). */
        json insertion(const Plan &plan)
        {
            json doc;
            writePuncture(doc, plan, {});
            return doc;
        }

        /** A plan of several punctures: the totals, then each puncture's insertion. */
        json severalPunctures(const Plan &plan)
        {
            json doc;
            doc["feasible"] = true;
            doc["radius"] = finite(plan.radius, "radius");
            doc["punctures"] = plan.punctures;
            doc["order"] = plan.order;
            if (!plan.targetLabels.empty())
                doc["target_labels"] = plan.targetLabels;
            doc["tissue_damage"] = finite(plan.tissueDamage, "tissue damage");
            doc["retraction_length"] = finite(plan.retractionLength, "retraction length");
            doc["turns"] = plan.turns;
            doc["insertions"] = json::array();
            for (const Plan &p : plan.puncturePlans)
                doc["insertions"].push_back(insertion(p));
            return doc;
        }
    }  // namespace

    namespace
    {
        /** \e doc as the plan file holds it. A reason may quote a file's path, which on Linux
            need not be UTF-8: such bytes become U+FFFD rather than an exception. */
        std::string dumped(const json &doc)
        {
            return doc.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
        }
    }  // namespace

    std::string planToJson(const Plan &plan)
    {
        json doc;
        doc["feasible"] = plan.feasible;
        if (!plan.feasible)
        {
            doc["reason"] = plan.reason;
            return dumped(doc);
        }
        if (plan.punctures > 1)
            return dumped(severalPunctures(plan));
        doc["radius"] = finite(plan.radius, "radius");
        writePuncture(doc, plan, plan.targetLabels);
        doc["punctures"] = plan.punctures;
        return dumped(doc);
    }

    void writePlanFile(const Plan &plan, const std::string &path)
    {
        const std::string text = planToJson(plan);
        std::ofstream out(path);
        // A short plan is only buffered until the flush: a full disk shows there.
        if (!out || !(out << text) || !out.flush())
            throw std::runtime_error(path + ": cannot write the plan file");
    }
}  // namespace needleplan
