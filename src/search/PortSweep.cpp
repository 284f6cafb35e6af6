#include "needleplan/search/PortSweep.h"

#include "needleplan/search/MultiTargetSearch.h"

#include <algorithm>
#include <atomic>
#include <limits>
#include <mutex>
#include <thread>

namespace needleplan
{
    namespace
    {
        constexpr double kInfinity = std::numeric_limits<double>::infinity();

        /** 0 .. n-1 in bit-reversed (van der Corput) order: every prefix is spread evenly. */
        std::vector<std::size_t> coarseToFine(std::size_t n)
        {
            unsigned bits = 0;
            while ((std::size_t(1) << bits) < n)
                ++bits;
            std::vector<std::size_t> order;
            order.reserve(n);
            for (std::size_t k = 0; k < (std::size_t(1) << bits); ++k)
            {
                std::size_t reversed = 0;
                for (unsigned b = 0; b < bits; ++b)
                    reversed |= ((k >> b) & 1u) << (bits - 1 - b);
                if (reversed < n)
                    order.push_back(reversed);
            }
            return order;
        }

        unsigned workerCount(unsigned threads, std::size_t work)
        {
            const unsigned wanted = threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : threads;
            return unsigned(std::min<std::size_t>(wanted, std::max<std::size_t>(work, 1)));
        }
    }  // namespace

    PortSweep::PortSweep(const MultiTargetSearch &search, std::vector<Eigen::Vector3d> ports)
      : search_(search)
      , ports_(std::move(ports))
      , visitOrder_(coarseToFine(ports_.size()))
      , perOrder_(search.orders().size(), std::vector<double>(ports_.size(), kInfinity))
      , minimum_(ports_.size(), kInfinity)
      , chains_(ports_.size())
      , patternChains_(ports_.size())
    {
    }

    void PortSweep::solvePort(std::size_t p)
    {
        // Without the exhaustive search (search.orders() empty) only the best over orders is known.
        const std::vector<std::vector<int>> &orders = search_.orders();
        if (orders.empty())
        {
            BestChains found = search_.bestChainsOverOrders(ports_[p]);
            patternChains_[p] = std::move(found.pattern);
            if (found.best)
                minimum_[p] = found.best->damage();
            chains_[p] = std::move(found.best);
            return;
        }
        for (std::size_t o = 0; o < orders.size(); ++o)
        {
            BestChains found = search_.bestChains(ports_[p], orders[o]);
            if (found.pattern && (!patternChains_[p] || found.pattern->damage() < patternChains_[p]->damage()))
                patternChains_[p] = std::move(found.pattern);
            std::optional<InsertionChain> &chain = found.best;
            if (!chain)
                continue;
            const double damage = chain->damage();
            perOrder_[o][p] = damage;
            if (damage < minimum_[p])
            {
                minimum_[p] = damage;
                chains_[p] = std::move(chain);
            }
        }
    }

    bool PortSweep::advance(unsigned threads, const std::function<bool()> &stop, const Progress &progress)
    {
        const std::size_t total = ports_.size();
        const std::size_t start = searched_;
        std::atomic<std::size_t> next{start};
        std::size_t done = start;
        double best = kInfinity;
        for (std::size_t i = 0; i < start; ++i)
            best = std::min(best, minimum_[visitOrder_[i]]);
        std::mutex mutex;

        // A worker asks stop() before it claims a slot, so every claimed slot gets finished and
        // the searched ports stay a prefix of the visiting order.
        auto worker = [&]() {
            while (!(stop && stop()))
            {
                const std::size_t slot = next++;
                if (slot >= total)
                    return;
                const std::size_t p = visitOrder_[slot];
                solvePort(p);
                std::lock_guard<std::mutex> lock(mutex);
                ++done;
                best = std::min(best, minimum_[p]);
                if (progress)
                    progress(done, total, best);
            }
        };
        const unsigned count = workerCount(threads, total - start);
        std::vector<std::thread> pool;
        for (unsigned i = 1; i < count; ++i)
            pool.emplace_back(worker);
        worker();
        for (std::thread &t : pool)
            t.join();
        searched_ = std::min(next.load(), total);
        return complete();
    }

    std::optional<InsertionChain> PortSweep::bestPattern() const
    {
        std::optional<std::size_t> best;
        for (std::size_t p = 0; p < ports_.size(); ++p)
            if (patternChains_[p] && (!best || patternChains_[p]->damage() < patternChains_[*best]->damage()))
                best = p;
        return best ? patternChains_[*best] : std::nullopt;
    }

    std::optional<std::size_t> PortSweep::bestPort() const
    {
        std::optional<std::size_t> best;
        for (std::size_t p = 0; p < ports_.size(); ++p)
            if (chains_[p] && (!best || minimum_[p] < minimum_[*best]))
                best = p;
        return best;
    }
}  // namespace needleplan
