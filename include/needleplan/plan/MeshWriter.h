#ifndef NEEDLEPLAN_PLAN_MESH_WRITER_H
#define NEEDLEPLAN_PLAN_MESH_WRITER_H

#include "needleplan/geometry/TriangleMesh.h"
#include "needleplan/plan/MeshReader.h"

#include <optional>
#include <string>

namespace needleplan
{
    /** \brief Writes \e mesh as binary PLY (path ending in .ply) or binary STL (.stl), the
        extension compared case-insensitively, through assimp's exporter. Vertices are written
        in single precision (both formats' usual vertex type, and assimp's). With \e space, the
        file declares its coordinate system as 3D Slicer does ("comment SPACE=RAS" in the PLY
        header, "SPACE=RAS" in the STL header; meshFileCoordinateSystem() reads it back), so
        Slicer places it without guessing (it takes an untagged file for LPS). Throws MeshError
        naming the file for another extension, an empty or non-finite mesh, or a failed write. */
    void writeMeshFile(const TriangleMesh &mesh, const std::string &path,
                       std::optional<CoordinateSystem> space = std::nullopt);
}  // namespace needleplan

#endif
