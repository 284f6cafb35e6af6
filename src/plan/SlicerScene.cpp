#include "needleplan/plan/SlicerScene.h"

#include "needleplan/plan/MeshWriter.h"
#include "needleplan/plan/PathResampling.h"
#include "needleplan/plan/PlanSampling.h"
#include "needleplan/plan/TubeMesh.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <optional>
#include <set>
#include <stdexcept>

namespace needleplan
{
    namespace
    {
        std::vector<TipSample> pathSamples(const Plan &plan)
        {
            return sampleTipMotion(plan, drawnPathSpacing(plan.radius, plan.tissueDamage + plan.retractionLength));
        }

        bool isInsert(const Plan &plan, int step)
        {
            return step >= 0 && plan.steps[std::size_t(step)].action == PlanStep::Action::Insert;
        }

        /** \e meshes as one mesh (the tubes of several insertions; they may overlap). */
        TriangleMesh merged(const std::vector<TriangleMesh> &meshes)
        {
            TriangleMesh all;
            for (const TriangleMesh &m : meshes)
            {
                const int offset = int(all.vertices.size());
                all.vertices.insert(all.vertices.end(), m.vertices.begin(), m.vertices.end());
                for (const Eigen::Vector3i &t : m.triangles)
                    all.triangles.push_back(t + Eigen::Vector3i::Constant(offset));
            }
            return all;
        }

        std::string targetLabel(const Problem &problem, std::size_t i)
        {
            return i < problem.targetLabels.size() ? problem.targetLabels[i] : "target " + std::to_string(i + 1);
        }

        /** \e label, or where a point already has it, the first of "label (entry)",
            "label (entry 2)", ... that none has: a point list's labels are unique. */
        std::string unusedLabel(const std::string &label, const std::set<std::string> &used)
        {
            std::string candidate = label;
            for (std::size_t k = 1; used.count(candidate) != 0; ++k)
                candidate = label + " (entry" + (k == 1 ? "" : " " + std::to_string(k)) + ")";
            return candidate;
        }

        /** The port (each puncture's: "port 1", "port 2", ...; made unique beside a target of
            that label), then the targets in their numbering, labelled as the plan names them. */
        std::vector<MarkupsPoint> portAndTargets(const Problem &problem, const Plan &plan)
        {
            std::set<std::string> used;
            for (std::size_t i = 0; i < problem.targets.size(); ++i)
                used.insert(targetLabel(problem, i));
            std::vector<MarkupsPoint> points;
            const std::vector<const Plan *> punctures = puncturesOf(plan);
            for (std::size_t k = 0; k < punctures.size(); ++k)
            {
                const std::string label =
                    unusedLabel(punctures.size() == 1 ? "port" : "port " + std::to_string(k + 1), used);
                used.insert(label);
                points.push_back({label, punctures[k]->port});
            }
            for (std::size_t i = 0; i < problem.targets.size(); ++i)
                points.push_back({targetLabel(problem, i), problem.targets[i]});
            return points;
        }

        /** The most characters of an obstacle's name in its file's name. */
        constexpr std::size_t kMostNameCharacters = 64;

        bool isFileSafe(char c)
        {
            return std::isalnum((unsigned char)c) || c == '-';
        }

        /** \e text without \e prefix and \e suffix, if it has both (and something between). */
        std::optional<std::string> between(const std::string &text, const std::string &prefix,
                                           const std::string &suffix)
        {
            if (text.size() <= prefix.size() + suffix.size() || text.rfind(prefix, 0) != 0 ||
                text.compare(text.size() - suffix.size(), suffix.size(), suffix) != 0)
                return std::nullopt;
            return text.substr(prefix.size(), text.size() - prefix.size() - suffix.size());
        }

        /** The length of the number from 1, without leading zeros, that \e text begins with (0 if none). */
        std::size_t indexLength(const std::string &text)
        {
            if (text.empty() || text[0] < '1' || text[0] > '9')
                return 0;
            const std::size_t end = text.find_first_not_of("0123456789");
            return end == std::string::npos ? text.size() : end;
        }

        bool sameFile(const std::filesystem::path &a, const std::string &b)
        {
            std::error_code ec;
            return std::filesystem::equivalent(a, b, ec) && !ec;
        }
    }  // namespace

    bool slicer_files::isSceneFile(const std::string &name)
    {
        if (name == kPath || name == kPoints || name == kChannel)
            return true;
        if (const auto k = between(name, "path_", ".mrk.json"))
            return indexLength(*k) == k->size();
        const auto obstacle = between(name, "obstacle_", ".ply");
        if (!obstacle)
            return false;
        const std::size_t index = indexLength(*obstacle);
        if (index == 0 || index == obstacle->size())
            return index != 0;
        // obstacle_<k>_<name>: the name as obstacleFile() makes it, 1 to 64 file-safe characters.
        const std::string safe = obstacle->substr(index + 1);
        return (*obstacle)[index] == '_' && !safe.empty() && safe.size() <= kMostNameCharacters &&
               std::all_of(safe.begin(), safe.end(), [](char c) { return isFileSafe(c) || c == '_'; });
    }

    std::string slicer_files::pathFile(std::size_t k, std::size_t punctures)
    {
        return punctures == 1 ? kPath : "path_" + std::to_string(k) + ".mrk.json";
    }

    std::string slicer_files::obstacleFile(std::size_t k, const std::string &name)
    {
        // The name's first characters only: a file name has at most 255 bytes, and the index
        // already tells the obstacles apart.
        std::string safe;
        for (const char c : name.substr(0, kMostNameCharacters))
            safe += isFileSafe(c) ? c : '_';
        return "obstacle_" + std::to_string(k) + (safe.empty() ? "" : "_" + safe) + ".ply";
    }

    std::vector<Eigen::Vector3d> slicerPathPoints(const Plan &plan)
    {
        std::vector<Eigen::Vector3d> points;
        for (const TipSample &s : pathSamples(plan))
            if (points.empty() || s.frame.position() != points.back())
                points.push_back(s.frame.position());
        return points;
    }

    std::vector<std::vector<Eigen::Vector3d>> channelCentreLines(const Plan &plan)
    {
        std::vector<std::vector<Eigen::Vector3d>> lines;
        const std::vector<TipSample> samples = pathSamples(plan);
        for (std::size_t k = 1; k < samples.size(); ++k)
        {
            if (!isInsert(plan, samples[k].step))
                continue;
            // An insertion starts where the sample before its first step's samples is.
            if (!isInsert(plan, samples[k - 1].step))
                lines.push_back({samples[k - 1].frame.position()});
            lines.back().push_back(samples[k].frame.position());
        }
        return lines;
    }

    double channelTubeRadius(const Problem &problem)
    {
        return std::max(0.5 * problem.needleDiameter, 0.25);
    }

    void clearSlicerScene(const std::string &directory, const std::vector<std::string> &inputs)
    {
        // A directory that cannot be listed holds nothing this could find to remove.
        std::error_code listing;
        std::vector<std::filesystem::path> stale;
        for (const auto &entry : std::filesystem::directory_iterator(directory, listing))
        {
            std::error_code ec;
            if (entry.is_regular_file(ec) && slicer_files::isSceneFile(entry.path().filename().string()))
                stale.push_back(entry.path());
        }
        // Before anything is removed: a scene written here would replace the problem's own file.
        for (const std::filesystem::path &file : stale)
            for (const std::string &input : inputs)
                if (sameFile(file, input))
                    throw std::runtime_error(file.string() + ": is the problem's own file, which the Slicer files "
                                                             "would replace; write them into another directory");
        for (const std::filesystem::path &file : stale)
        {
            std::error_code ec;
            if (!std::filesystem::remove(file, ec) || ec)
                throw std::runtime_error(file.string() + ": cannot remove the Slicer file of an earlier plan");
        }
    }

    void writeSlicerScene(const Problem &problem, const Plan &plan, const std::string &directory)
    {
        if (!plan.feasible)
            throw std::invalid_argument("writeSlicerScene: no plan to write");
        const std::filesystem::path dir(directory);
        const CoordinateSystem frame = problem.coordinateSystem;
        const std::vector<const Plan *> punctures = puncturesOf(plan);
        for (std::size_t k = 0; k < punctures.size(); ++k)
            writeMarkupsCurve((dir / slicer_files::pathFile(k + 1, punctures.size())).string(),
                              slicerPathPoints(*punctures[k]), frame,
                              punctures.size() == 1 ? "needle path" : "needle path " + std::to_string(k + 1));
        writeMarkupsPointList((dir / slicer_files::kPoints).string(), portAndTargets(problem, plan), frame,
                              "port and targets");
        std::vector<TriangleMesh> tubes;
        for (const Plan *puncture : punctures)
            for (const std::vector<Eigen::Vector3d> &line : channelCentreLines(*puncture))
                tubes.push_back(tubeMesh(line, channelTubeRadius(problem)));
        writeMeshFile(merged(tubes), (dir / slicer_files::kChannel).string(), frame);
        for (std::size_t k = 0; k < problem.meshes.size(); ++k)
            writeMeshFile(problem.meshes[k].mesh,
                          (dir / slicer_files::obstacleFile(k + 1, problem.meshes[k].traits.name)).string(), frame);
    }
}  // namespace needleplan
