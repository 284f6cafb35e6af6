#include "needleplan/search/MultiTargetSearch.h"

#include "needleplan/geometry/Angles.h"
#include "needleplan/geometry/FirstArcFamily.h"
#include "needleplan/geometry/ReachabilityTori.h"
#include "needleplan/geometry/TurningPoint.h"

#include "needleplan/search/PortSweep.h"

#include <algorithm>
#include <limits>
#include <numeric>

namespace needleplan
{
    namespace
    {
        constexpr double kInfinity = std::numeric_limits<double>::infinity();
        /** extend()'s answer when no arc of the branch was found blocked. */
        constexpr std::size_t kAllValid = std::numeric_limits<std::size_t>::max();

        std::vector<std::vector<int>> allOrders(std::size_t n)
        {
            std::vector<int> order(n);
            std::iota(order.begin(), order.end(), 0);
            std::vector<std::vector<int>> orders;
            do
                orders.push_back(order);
            while (std::next_permutation(order.begin(), order.end()));
            return orders;
        }

        /** The arcs of the first-arc family that leave the port into the tissue. */
        bool entersTissue(const Arc &first)
        {
            return first.e2.z() > 0.0;
        }

        /** The paper's pattern allows later arcs a forward angle in (0, pi). */
        bool allowedForwardAngle(const Arc &arc)
        {
            return arc.angle > 0.0 && arc.angle < kPi;
        }
    }  // namespace

    /** The chain being grown depth-first, which of its arcs are known valid, and the best
        complete chain so far. */
    struct MultiTargetSearch::Branch
    {
        InsertionChain current;
        std::vector<char> validated;
        double cost{0.0};
        InsertionChain best;
        double bestCost{kInfinity};

        void start(const Arc &first, double rotation)
        {
            current.arcs.assign(1, first);
            current.rotation = rotation;
            validated.assign(1, 0);
            cost = first.length();
        }
        void push(const TurningPoint &tp, double newCost)
        {
            current.arcs.push_back(tp.next);
            current.turnParams.push_back(tp.s);
            current.spins.push_back(tp.spin);
            validated.push_back(0);
            cost = newCost;
        }
        void pop(double oldCost)
        {
            current.arcs.pop_back();
            current.turnParams.pop_back();
            current.spins.pop_back();
            validated.pop_back();
            cost = oldCost;
        }
    };

    MultiTargetSearch::MultiTargetSearch(double radius, std::vector<Eigen::Vector3d> targets,
                                         const ArcValidator *validator, SearchSettings settings)
      : radius_(radius)
      , targets_(std::move(targets))
      , validator_(validator)
      , settings_(std::move(settings))
      , orders_(allOrders(targets_.size()))
    {
    }

    std::size_t MultiTargetSearch::extend(Branch &branch, std::size_t depth) const
    {
        const std::vector<int> &order = branch.current.order;
        if (depth + 1 == order.size())
            return acceptIfValid(branch);
        const Arc arc = branch.current.arcs[depth];
        const Eigen::Vector3d &target = targets_[order[depth + 1]];
        if (settings_.reachabilityFilter && !mayReach(arc, target))
            return kAllValid;
        for (const TurningPoint &tp : findTurningPoints(arc, target))
        {
            const double cost = branch.cost + tp.next.length();
            // Later arcs only add length, so a branch already as long as the best cannot win.
            if (!allowedForwardAngle(tp.next) || cost >= branch.bestCost)
                continue;
            const double before = branch.cost;
            branch.push(tp, cost);
            const std::size_t blocked = extend(branch, depth + 1);
            branch.pop(before);
            if (blocked <= depth)
                return blocked;  // this arc or an earlier one is blocked: so is every branch of it
        }
        return kAllValid;
    }

    std::size_t MultiTargetSearch::acceptIfValid(Branch &branch) const
    {
        // Validity is checked last and once per arc: only a chain that would become the best
        // pays for it, and an arc found blocked cuts off every branch grown from it.
        for (std::size_t k = 0; k < branch.current.arcs.size(); ++k)
        {
            if (branch.validated[k])
                continue;
            if (validator_ != nullptr && !validator_->isArcValid(branch.current.arcs[k]))
                return k;
            branch.validated[k] = 1;
        }
        branch.bestCost = branch.cost;
        branch.best = branch.current;
        return kAllValid;
    }

    std::optional<InsertionChain> MultiTargetSearch::bestChain(const Eigen::Vector3d &port,
                                                               const std::vector<int> &order) const
    {
        const Eigen::Vector3d &first = targets_[order[0]];
        const FirstArcFamily family = order.size() > 1 ? FirstArcFamily(port, first, radius_, targets_[order[1]])
                                                       : FirstArcFamily(port, first, radius_);
        if (!family.exists())
            return std::nullopt;
        Branch branch;
        branch.current.port = port;
        branch.current.order = order;
        branch.current.arcs.reserve(order.size());
        const unsigned n = settings_.rotationSamples;
        for (unsigned k = 0; k < n && family.arcLength() < branch.bestCost; ++k)
        {
            const double alpha = 2.0 * kPi * double(k) / double(n);
            const Arc arc = family.arcAt(alpha);
            if (!entersTissue(arc))
                continue;
            branch.start(arc, alpha);
            extend(branch, 0);
        }
        if (branch.bestCost == kInfinity)
            return std::nullopt;
        return branch.best;
    }

    SearchResult MultiTargetSearch::run(const PortGrid &grid) const
    {
        std::vector<Eigen::Vector3d> ports(grid.size());
        for (std::size_t p = 0; p < ports.size(); ++p)
            ports[p] = grid.port(p);
        PortSweep sweep(*this, std::move(ports));
        PortSweep::Progress progress;
        if (settings_.progress)
            progress = [this](std::size_t done, std::size_t total, double) { settings_.progress(done, total); };
        sweep.advance(settings_.threads, {}, progress);

        SearchResult result;
        result.maps.grid = grid;
        result.maps.orders = orders_;
        result.maps.perOrder = sweep.perOrder();
        result.maps.minimum = sweep.minimum();
        result.maps.bestOrder = sweep.bestOrder();
        if (const std::optional<std::size_t> best = sweep.bestPort())
        {
            result.best = sweep.chainAt(*best);
            result.bestPort = *best;
        }
        return result;
    }
}  // namespace needleplan
