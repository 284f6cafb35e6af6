#include "needleplan/search/Refinement.h"

#include "needleplan/geometry/Angles.h"

#include <boost/math/tools/minima.hpp>

#include <algorithm>
#include <array>
#include <cstdint>

namespace needleplan
{
    namespace
    {
        /** (x, y, rotation): the three coordinates refined. */
        using Point = std::array<double, 3>;

        double gridStep(double lo, double hi, std::size_t n)
        {
            return n > 1 ? (hi - lo) / double(n - 1) : 0.0;
        }
    }  // namespace

    Refinement refineChain(const MultiTargetSearch &search, const InsertionChain &gridBest, const PortGrid &ports,
                           unsigned rounds)
    {
        Refinement result;
        result.chain = gridBest;
        result.gridDamage = result.refinedDamage = gridBest.damage();
        const std::array<double, 3> lo{ports.xMin, ports.yMin, -1e300};
        const std::array<double, 3> hi{ports.xMax, ports.yMax, 1e300};
        std::array<double, 3> step{gridStep(ports.xMin, ports.xMax, ports.nx), gridStep(ports.yMin, ports.yMax, ports.ny),
                                   2.0 * kPi / 360.0};
        Point best{gridBest.port.x(), gridBest.port.y(), gridBest.rotation};
        // A blocked or unreachable trial costs more than any real chain, but stays finite so
        // that Brent's parabolic steps stay defined.
        const double penalty = 10.0 * result.gridDamage + 1.0;
        auto evaluate = [&](const Point &p) -> std::pair<double, std::optional<InsertionChain>> {
            ++result.evaluations;
            auto chain = search.bestChainAt(Eigen::Vector3d(p[0], p[1], ports.z), gridBest.order, p[2]);
            return chain ? std::make_pair(chain->damage(), chain) : std::make_pair(penalty, chain);
        };
        for (unsigned round = 0; round < rounds; ++round)
        {
            for (int c = 0; c < 3; ++c)
            {
                const double a = std::max(lo[c], best[c] - step[c]);
                const double b = std::min(hi[c], best[c] + step[c]);
                if (!(b > a))
                    continue;
                Point trial = best;
                std::uintmax_t iterations = 40;
                const auto [argmin, value] = boost::math::tools::brent_find_minima(
                    [&](double v) {
                        trial[c] = v;
                        return evaluate(trial).first;
                    },
                    a, b, 30, iterations);
                trial[c] = argmin;
                const auto [damage, chain] = evaluate(trial);
                if (chain && damage < result.refinedDamage)
                {
                    result.refinedDamage = damage;
                    result.chain = *chain;
                    best = trial;
                }
                (void)value;
            }
            for (double &s : step)
                s *= 0.5;
        }
        return result;
    }
}  // namespace needleplan
