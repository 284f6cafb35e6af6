#include "needleplan/plan/CoordinateSystem.h"

namespace needleplan
{
    const char *toString(CoordinateSystem frame)
    {
        return frame == CoordinateSystem::RAS ? "RAS" : "LPS";
    }

    Eigen::Vector3d convertCoordinates(const Eigen::Vector3d &p, CoordinateSystem from, CoordinateSystem to)
    {
        if (from == to)
            return p;
        return {-p.x(), -p.y(), p.z()};
    }

    std::optional<CoordinateSystem> declaredCoordinateSystem(const std::string &text)
    {
        for (const CoordinateSystem frame : {CoordinateSystem::RAS, CoordinateSystem::LPS})
            if (text.find(coordinateSystemTag(frame)) != std::string::npos)
                return frame;
        return std::nullopt;
    }

    std::string coordinateSystemTag(CoordinateSystem frame)
    {
        return std::string("SPACE=") + toString(frame);
    }
}  // namespace needleplan
