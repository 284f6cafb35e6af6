#include "needleplan/plan/PathResampling.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace needleplan
{
    namespace
    {
        /** Spacings are met with this relative margin, so that the rounding of the points
            (an ulp or two of their coordinates) cannot push a gap past the spacing. */
        constexpr double kMargin = 1e-9;

        void checkSpacing(double h)
        {
            if (!(std::isfinite(h) && h > 0))
                throw std::invalid_argument("path resampling: the spacing must be finite and > 0, not " +
                                            std::to_string(h));
        }

        /** The fewest steps of at most \e step each covering \e total (at least 1). */
        std::size_t stepsFor(double total, double step)
        {
            const double n = std::ceil(total / step);
            if (!(n < 1e9))  // a path of a billion points is a caller's mistake, not a drawing
                throw std::invalid_argument("path resampling: the spacing is too small for the path");
            return std::max<std::size_t>(1, std::size_t(n));
        }
    }  // namespace

    double drawnPathSpacing(double radius, double pathLength)
    {
        return std::max(std::min(1.0, radius / 50.0), pathLength / double(kMostDrawnPoints));
    }

    std::size_t arcSteps(double radius, double angle, double maxSpacing)
    {
        checkSpacing(maxSpacing);
        if (!(std::isfinite(radius) && radius > 0))
            throw std::invalid_argument("path resampling: the arc radius must be finite and > 0");
        if (!(std::isfinite(angle) && angle >= 0))
            throw std::invalid_argument("path resampling: the arc angle must be finite and >= 0");
        const double h = maxSpacing * (1 - kMargin);
        if (h >= 2 * radius)
            return 1;
        // A step of angle a has chord 2 R sin(a / 2) <= h exactly when a <= 2 asin(h / 2R).
        return stepsFor(angle, 2 * std::asin(h / (2 * radius)));
    }

    std::vector<Eigen::Vector3d> resamplePolyline(const std::vector<Eigen::Vector3d> &polyline, double maxSpacing)
    {
        checkSpacing(maxSpacing);
        for (const Eigen::Vector3d &p : polyline)
            if (!p.allFinite())
                throw std::invalid_argument("path resampling: a vertex is not finite");
        std::vector<Eigen::Vector3d> out;
        if (polyline.empty())
            return out;
        out.push_back(polyline.front());
        for (std::size_t i = 1; i < polyline.size(); ++i)
        {
            const Eigen::Vector3d &a = polyline[i - 1], &b = polyline[i];
            const std::size_t n = stepsFor((b - a).norm(), maxSpacing * (1 - kMargin));
            for (std::size_t k = 1; k < n; ++k)
                out.push_back(a + (b - a) * (double(k) / double(n)));
            out.push_back(b);  // the vertex itself, not a + (b - a) * 1
        }
        return out;
    }
}  // namespace needleplan
