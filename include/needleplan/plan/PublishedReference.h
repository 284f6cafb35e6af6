#ifndef NEEDLEPLAN_PLAN_PUBLISHED_REFERENCE_H
#define NEEDLEPLAN_PLAN_PUBLISHED_REFERENCE_H

#include <optional>
#include <string>
#include <vector>

namespace needleplan
{
    /** \brief Published results for a problem (e.g. the paper's Table I), printed beside the
        plan by the CLI. Display only: the search never reads it. Every field is optional. */
    struct PublishedReference
    {
        /** \brief Where the numbers come from. */
        std::string source;
        /** \brief Target order (numbers from 1). */
        std::vector<int> order;
        /** \brief Port (x, y). */
        std::vector<double> port;
        /** \brief Insertion direction. */
        std::vector<double> insertionDirection;
        /** \brief Insertion lengths, in order. */
        std::vector<double> insertions;
        /** \brief Retraction lengths, in order. */
        std::vector<double> retractions;
        /** \brief Turning angles in degrees, in order. */
        std::vector<double> turnAnglesDeg;
        /** \brief Total tissue damage. */
        std::optional<double> tissueDamage;
        /** \brief Total of independent flexible insertions. */
        std::optional<double> independentFlexible;
        /** \brief Total of independent straight insertions. */
        std::optional<double> independentStraight;
    };
}  // namespace needleplan

#endif
