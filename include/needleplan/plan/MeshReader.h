#ifndef NEEDLEPLAN_PLAN_MESH_READER_H
#define NEEDLEPLAN_PLAN_MESH_READER_H

#include "needleplan/geometry/TriangleMesh.h"

#include <stdexcept>
#include <string>

namespace needleplan
{
    /** \brief Raised for a mesh file that cannot be used; what() is one line naming the file. */
    class MeshError : public std::runtime_error
    {
    public:
        using std::runtime_error::runtime_error;
    };

    /** \brief Reads a closed triangle mesh (STL, OBJ, or any format assimp reads) with every
        node transform applied and coincident vertices merged. Throws MeshError for a missing or
        unreadable file, a file without triangles, or a surface that is not closed. */
    TriangleMesh readMeshFile(const std::string &path);
}  // namespace needleplan

#endif
