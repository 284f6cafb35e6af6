#ifndef NEEDLEPLAN_SRC_PLAN_FIELD_CHECKS_H
#define NEEDLEPLAN_SRC_PLAN_FIELD_CHECKS_H

// The checks of one value, shared by the problem validation (on a Problem's members) and the
// file reader (on the file's values, where a value must be checked before it can be stored:
// an integer out of its range), so that both raise the same message. Inside the core only.

#include <Eigen/Core>

#include <cstddef>
#include <string>

namespace needleplan::detail
{
    /** \e v with up to 12 significant digits, as errors print numbers. */
    std::string formatNumber(double v);
    /** \e v for an error that says it exceeds a limit: formatNumber(), or the fewest digits
        (up to 17) that read back as \e v where 12 would read back as another double, which
        could be the limit itself (1000000000001 would print as 1e+12). */
    std::string formatBeyondLimit(double v);

    /** "(x, y, z)", as errors print points. */
    std::string formatPoint(const Eigen::Vector3d &p);

    /** Throws ProblemError("field '<path>': <what>"). */
    [[noreturn]] void failField(const std::string &path, const std::string &what);

    /** A finite number within +-limit::kMaxMagnitude. */
    void checkNumber(const std::string &path, double v);

    /** A number (checkNumber) > 0. */
    void checkPositive(const std::string &path, double v);

    /** An integer from \e lo to \e hi. */
    void checkInteger(const std::string &path, long long v, long long lo, long long hi);
    void checkInteger(const std::string &path, unsigned long long v, long long lo, long long hi);

    /** A list of \e lo to \e hi entries. */
    void checkEntries(const std::string &path, std::size_t n, std::size_t lo, std::size_t hi);

    /** A number (checkNumber) >= 0. */
    void checkNonNegative(const std::string &path, double v);

    /** A mesh obstacle's transform: finite entries, the last row 0 0 0 1, an invertible 3x3
        part (a mesh mapped by it keeps its volume). */
    void checkTransform(const std::string &path, const Eigen::Matrix4d &transform);

    /** \e name in double quotes, escaped as in JSON, so that it prints on one line. */
    std::string quoted(const std::string &name);
}  // namespace needleplan::detail

#endif
