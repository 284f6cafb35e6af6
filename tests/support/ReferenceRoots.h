// An independent root finder for the turning-point function: dense bracketing plus Boost's
// TOMS 748. Slow and general; the tests compare the library's closed form against it.
#ifndef NEEDLEPLAN_TESTS_REFERENCE_ROOTS_H
#define NEEDLEPLAN_TESTS_REFERENCE_ROOTS_H

#include "needleplan/geometry/TurningPoint.h"

#include <boost/math/tools/toms748_solve.hpp>
#include <vector>

namespace testing_support
{
    inline std::vector<double> referenceRoots(const needleplan::Arc &arc, const Eigen::Vector3d &target,
                                              int samples = 4000)
    {
        auto g = [&](double s) { return needleplan::turningFunction(arc, s, target); };
        std::vector<double> roots;
        double s0 = 0.0, g0 = g(0.0);
        for (int k = 1; k <= samples; ++k)
        {
            const double s1 = arc.angle * k / samples, g1 = g(s1);
            if (g0 == 0.0)
                roots.push_back(s0);
            else if (g0 * g1 < 0.0)
            {
                std::uintmax_t iterations = 100;
                const auto bracket = boost::math::tools::toms748_solve(
                    g, s0, s1, g0, g1, boost::math::tools::eps_tolerance<double>(50), iterations);
                roots.push_back(0.5 * (bracket.first + bracket.second));
            }
            s0 = s1;
            g0 = g1;
        }
        if (g0 == 0.0)
            roots.push_back(s0);
        return roots;
    }
}  // namespace testing_support

#endif
