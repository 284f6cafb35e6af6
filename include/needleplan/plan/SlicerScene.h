#ifndef NEEDLEPLAN_PLAN_SLICER_SCENE_H
#define NEEDLEPLAN_PLAN_SLICER_SCENE_H

#include "needleplan/plan/Plan.h"
#include "needleplan/plan/Problem.h"
#include "needleplan/plan/SlicerMarkups.h"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace needleplan
{
    /** \brief The file names writeSlicerScene() writes into its directory. */
    namespace slicer_files
    {
        constexpr const char *kPath = "path.mrk.json";
        constexpr const char *kPoints = "points.mrk.json";
        constexpr const char *kChannel = "channel.ply";
        /** \brief The path of puncture k (from 1) of \e punctures: kPath for one puncture,
            path_<k>.mrk.json for several (Slicer reads one markup per file). */
        std::string pathFile(std::size_t k, std::size_t punctures);
        /** \brief Mesh obstacle k (from 1) as obstacle_<k>_<name>.ply, the name's first 64
            characters made file-safe. */
        std::string obstacleFile(std::size_t k, const std::string &name);
        /** \brief True if \e name (a file name, no directory) is one writeSlicerScene() may
            write: kPath, kPoints, kChannel, a pathFile() of k >= 1 or an obstacleFile(). */
        bool isSceneFile(const std::string &name);
    }  // namespace slicer_files

    /** \brief The tip's whole path through \e plan (one puncture) (the port, every insertion and retraction),
        as points no farther apart than drawnPathSpacing(plan.radius, its length) along it, with repeated
        points (a spin in place) dropped: the control points of the Slicer curve. Every target
        is one of them (to the plan's round-off). */
    std::vector<Eigen::Vector3d> slicerPathPoints(const Plan &plan);

    /** \brief The centre lines of the channel \e plan cuts: one polyline per insertion (a run of
        insert steps), sampled as slicerPathPoints() samples them. Retractions cut nothing. */
    std::vector<std::vector<Eigen::Vector3d>> channelCentreLines(const Plan &plan);

    /** \brief The radius of the drawn channel: half the needle's diameter, at least 0.25
        (a tube of 0.5 mm, visible over a CT slice). */
    double channelTubeRadius(const Problem &problem);

    /** \brief Writes a feasible \e plan of \e problem for 3D Slicer into the existing directory
        \e directory (docs/format.md, "3D Slicer files"), in the problem's coordinate system:
        the path as a markups curve (slicer_files::pathFile(): one per puncture), the port (each
        puncture's, labelled "port" or "port k", with " (entry)" added beside a target of that
        label) and the targets, by label, as a point list (kPoints), the channels of every
        puncture as a closed tube mesh (kChannel, binary PLY), and each
        mesh obstacle as it was read (selected, scaled and transformed; obstacleFile(), binary PLY),
        the meshes tagged with the coordinate system as Slicer reads it (writeMeshFile()),
        for Slicer and for the pictures.
        Throws std::runtime_error naming the file that cannot be written, std::invalid_argument
        for an infeasible plan. */
    void writeSlicerScene(const Problem &problem, const Plan &plan, const std::string &directory);

    /** \brief Removes from \e directory every file writeSlicerScene() may write
        (slicer_files::isSceneFile()), and no other: the CLI calls it first, so that no file of an
        earlier plan (another puncture count, another obstacle) is left beside the new plan's, or
        beside no plan. \e inputs are the problem's own files (the problem, its markups, its
        meshes): if one of them is such a file in \e directory, it throws std::runtime_error
        naming it before removing anything, since a scene written there would replace it. Also
        throws std::runtime_error naming a file that cannot be removed; a directory that cannot
        be listed is left as it is. */
    void clearSlicerScene(const std::string &directory, const std::vector<std::string> &inputs = {});
}  // namespace needleplan

#endif
