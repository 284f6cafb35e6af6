#ifndef NEEDLEPLAN_PLAN_PROBLEM_WRITER_H
#define NEEDLEPLAN_PLAN_PROBLEM_WRITER_H

#include "needleplan/plan/Problem.h"

#include <string>

namespace needleplan
{
    /** \brief \e problem as a problem document (docs/format.md, "Problem") that reads back to the
        same problem, every number to the last bit. Settings at their defaults are left out.
        Mesh files are written relative to \e meshBase if it is not empty (the directory the
        document will be saved in), else as stored. The reference block is not written. A mesh
        path that is not UTF-8 (which JSON cannot hold) throws std::invalid_argument. */
    std::string problemToJson(const Problem &problem, const std::string &meshBase = "");
}  // namespace needleplan

#endif
