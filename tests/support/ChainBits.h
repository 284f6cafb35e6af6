#ifndef NEEDLEPLAN_TESTS_SUPPORT_CHAIN_BITS_H
#define NEEDLEPLAN_TESTS_SUPPORT_CHAIN_BITS_H

// Bit-for-bit comparisons of numbers, maps and chains, for the tests that require two ways of
// computing a result to agree to the last bit.

#include "needleplan/plan/InsertionChain.h"

#include <Eigen/Core>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

namespace testing_support
{
    inline bool sameBits(double a, double b)
    {
        return std::memcmp(&a, &b, sizeof a) == 0;
    }

    inline bool sameBits(const Eigen::Vector3d &a, const Eigen::Vector3d &b)
    {
        return sameBits(a.x(), b.x()) && sameBits(a.y(), b.y()) && sameBits(a.z(), b.z());
    }

    inline bool sameBits(const std::vector<double> &a, const std::vector<double> &b)
    {
        return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
    }

    /** Every number of two chains, bit for bit; empty if they are the same, else what differs. */
    inline std::string chainDifference(const std::optional<needleplan::InsertionChain> &a,
                                       const std::optional<needleplan::InsertionChain> &b)
    {
        if (a.has_value() != b.has_value())
            return "one chain is missing";
        if (!a)
            return {};
        if (a->order != b->order || !sameBits(a->rotation, b->rotation) || !sameBits(a->port, b->port) ||
            a->arcs.size() != b->arcs.size())
            return "order, rotation, port or arc count";
        for (std::size_t k = 0; k < a->arcs.size(); ++k)
        {
            const needleplan::ChainArc &x = a->arcs[k], &y = b->arcs[k];
            if (x.target != y.target || x.startsOn != y.startsOn || !sameBits(x.turnParam, y.turnParam) ||
                !sameBits(x.spin, y.spin) || !sameBits(x.straight, y.straight) ||
                !sameBits(x.arc.center, y.arc.center) || !sameBits(x.arc.e1, y.arc.e1) ||
                !sameBits(x.arc.e2, y.arc.e2) || !sameBits(x.arc.radius, y.arc.radius) ||
                !sameBits(x.arc.angle, y.arc.angle))
                return "arc " + std::to_string(k);
        }
        return {};
    }
}  // namespace testing_support

#endif
