// TurnCache, the turning points branch and bound keeps by arc and target while it grows a
// branch: an entry is found only for the node and target it was added for, only until the
// branch that added it is released, and a node at the same index afterwards starts empty.
#include "TurnCache.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace needleplan::detail;

namespace
{
    CircleRoots rootsAt(double rho)
    {
        CircleRoots roots;
        roots.rho = rho;
        return roots;
    }
}  // namespace

TEST(TurnCache, EntriesBelongToTheirNodeAndTargetUntilTheirBranchIsReleased)
{
    TurnCache cache(3);
    EXPECT_EQ(cache.find(0, 0), nullptr);
    cache.add(4, 1, rootsAt(4.1));
    const std::size_t branch = cache.mark();
    cache.add(7, 2, rootsAt(7.2));
    cache.add(4, 2, rootsAt(4.2));  // a node that entered before the branch
    ASSERT_NE(cache.find(7, 2), nullptr);
    EXPECT_EQ(cache.find(7, 2)->roots.rho, 7.2);
    EXPECT_EQ(cache.find(4, 2)->roots.rho, 4.2);
    EXPECT_EQ(cache.find(7, 1), nullptr);
    EXPECT_EQ(cache.find(5, 2), nullptr);

    cache.release(branch);
    EXPECT_EQ(cache.find(7, 2), nullptr);
    ASSERT_NE(cache.find(4, 1), nullptr);
    EXPECT_EQ(cache.find(4, 1)->roots.rho, 4.1);
    EXPECT_EQ(cache.find(4, 2)->roots.rho, 4.2);

    // Another node at index 7: nothing of the first one's is left.
    cache.find(4, 1)->room(0.25);
    ArcTurns &fresh = cache.add(7, 0, rootsAt(7.0));
    EXPECT_EQ(fresh.known, 0u);
    EXPECT_EQ(cache.find(7, 2), nullptr);
    cache.reset(3);
    EXPECT_EQ(cache.find(4, 1), nullptr);
}

TEST(TurnCache, TurnsAreKeptByTheBitsOfTheirParameter)
{
    ArcTurns turns;
    EXPECT_EQ(turns.at(0.5), nullptr);
    ArcTurns::Turn *first = turns.room(0.5);
    ASSERT_NE(first, nullptr);
    first->found = true;
    ASSERT_NE(turns.at(0.5), nullptr);
    EXPECT_TRUE(turns.at(0.5)->found);
    EXPECT_EQ(turns.at(std::nextafter(0.5, 1.0)), nullptr);
    ASSERT_NE(turns.room(0.0), nullptr);
    EXPECT_EQ(turns.at(-0.0), nullptr);  // -0 and 0 give different bits downstream
    EXPECT_NE(turns.at(0.0), nullptr);
    EXPECT_EQ(turns.room(1.0), nullptr);  // two at most
}
