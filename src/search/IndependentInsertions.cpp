#include "needleplan/search/IndependentInsertions.h"

#include "needleplan/geometry/Angles.h"
#include "needleplan/geometry/FirstArcFamily.h"

#include <algorithm>

namespace needleplan
{
    bool IndependentInsertions::feasible() const
    {
        return std::all_of(insertions.begin(), insertions.end(), [](const SingleInsertion &s) { return s.feasible; });
    }

    double IndependentInsertions::total() const
    {
        double sum = 0.0;
        for (const SingleInsertion &s : insertions)
            sum += s.length;
        return sum;
    }

    namespace
    {
        /** True if some rotation of the family gives an arc that enters the tissue and is valid. */
        bool someArcAllowed(const FirstArcFamily &family, unsigned rotationSamples, const ArcValidator *validator)
        {
            for (unsigned k = 0; k < rotationSamples; ++k)
            {
                const Arc arc = family.arcAt(rotationSample(k, rotationSamples));
                if (arc.e2.z() > 0.0 && (validator == nullptr || validator->isArcValid(arc)))
                    return true;
            }
            return false;
        }

        /** The port of \e grid minimising \e length among those \e allowed admits. */
        template <typename Length, typename Allowed>
        SingleInsertion bestPort(const PortGrid &grid, Length length, Allowed allowed)
        {
            SingleInsertion best;
            for (std::size_t p = 0; p < grid.size(); ++p)
            {
                const Eigen::Vector3d port = grid.port(p);
                const double l = length(port);
                if ((!best.feasible || l < best.length) && allowed(port))
                    best = {true, port, l};
            }
            return best;
        }
    }  // namespace

    IndependentInsertions independentFlexibleInsertions(double radius, const std::vector<Eigen::Vector3d> &targets,
                                                        const PortGrid &grid, unsigned rotationSamples,
                                                        const ArcValidator *validator)
    {
        IndependentInsertions result;
        for (const Eigen::Vector3d &target : targets)
            result.insertions.push_back(bestPort(
                grid,
                [&](const Eigen::Vector3d &port) {
                    const FirstArcFamily family(port, target, radius);
                    return family.exists() ? family.arcLength() : 0.0;
                },
                [&](const Eigen::Vector3d &port) {
                    const FirstArcFamily family(port, target, radius);
                    return family.exists() && someArcAllowed(family, rotationSamples, validator);
                }));
        return result;
    }

    IndependentInsertions independentStraightInsertions(const std::vector<Eigen::Vector3d> &targets,
                                                        const PortGrid &grid, const ArcValidator *validator)
    {
        IndependentInsertions result;
        for (const Eigen::Vector3d &target : targets)
            result.insertions.push_back(bestPort(
                grid, [&](const Eigen::Vector3d &port) { return (target - port).norm(); },
                [&](const Eigen::Vector3d &port) {
                    return target.z() > port.z() && (validator == nullptr || validator->isSegmentValid(port, target));
                }));
        return result;
    }
}  // namespace needleplan
