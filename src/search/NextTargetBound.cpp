#include "needleplan/search/NextTargetBound.h"

#include "../geometry/ArcDistance.h"

#include <algorithm>
#include <limits>

namespace needleplan
{
    NextTargetBound::NextTargetBound(const std::vector<Arc> &channel, const std::vector<Eigen::Vector3d> &targets,
                                     int next, unsigned remaining)
      : next_(targets[std::size_t(next)])
    {
        for (std::size_t u = 0; u < targets.size() && count_ < later_.size(); ++u)
            if ((remaining & (1u << unsigned(u))) != 0 && int(u) != next)
                later_[count_++] = {targets[u], std::numeric_limits<double>::infinity(), (targets[u] - next_).norm()};
        for (const Arc &arc : channel)
        {
            const detail::ArcDistance distance(arc);
            for (std::size_t i = 0; i < count_; ++i)
                later_[i].toChannel = std::min(later_[i].toChannel, distance(later_[i].point));
        }
    }

    double NextTargetBound::from(const Eigen::Vector3d &start) const
    {
        const double chord = (next_ - start).norm();
        double after = 0.0;
        for (std::size_t i = 0; i < count_; ++i)
        {
            const Later &later = later_[i];
            const double fromPath = 0.5 * ((later.point - start).norm() + later.toNext - chord);
            after = std::max(after, std::min(later.toChannel, fromPath));
        }
        return chord + after;
    }
}  // namespace needleplan
