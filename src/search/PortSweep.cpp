#include "needleplan/search/PortSweep.h"

#include "needleplan/search/MultiTargetSearch.h"

#include <algorithm>
#include <exception>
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

        /** The stop request the workers share: asked one call at a time, true for good once it
            was true, and true at once after a worker failed. */
        class SharedStop
        {
        public:
            explicit SharedStop(const StopRequest &stop) : stop_(stop)
            {
            }
            bool operator()()
            {
                if (stopped_.load(std::memory_order_relaxed))
                    return true;
                if (!stop_)
                    return false;
                std::lock_guard<std::mutex> lock(mutex_);
                if (!stopped_ && stop_())
                    stopped_ = true;
                return stopped_.load();
            }
            void force()
            {
                stopped_ = true;
            }

        private:
            const StopRequest &stop_;
            std::mutex mutex_;
            std::atomic<bool> stopped_{false};
        };

        /** The slots of the ports not searched to the end yet, in visiting order. */
        std::vector<std::size_t> pendingSlots(const std::vector<char> &done)
        {
            std::vector<std::size_t> pending;
            for (std::size_t slot = 0; slot < done.size(); ++slot)
                if (!done[slot])
                    pending.push_back(slot);
            return pending;
        }

        /** The least damage of the ports searched to the end (by slot of \e visitOrder). */
        double bestOfDonePorts(const std::vector<char> &done, const std::vector<std::size_t> &visitOrder,
                               const std::vector<double> &minimum)
        {
            double best = kInfinity;
            for (std::size_t slot = 0; slot < done.size(); ++slot)
                if (done[slot])
                    best = std::min(best, minimum[visitOrder[slot]]);
            return best;
        }

        /** Runs \e work on \e count threads, this one among them. A worker's exception must
            not reach std::thread (std::terminate): the first is kept, the others stopped through
            \e shared, and it is rethrown once every worker has joined. */
        template <class Work>
        void runOnThreads(unsigned count, Work &work, SharedStop &shared)
        {
            std::mutex mutex;
            std::exception_ptr failure;
            auto worker = [&]() {
                try
                {
                    work();
                }
                catch (...)
                {
                    std::lock_guard<std::mutex> lock(mutex);
                    if (!failure)
                        failure = std::current_exception();
                    shared.force();
                }
            };
            std::vector<std::thread> pool;
            pool.reserve(count);
            try
            {
                for (unsigned i = 1; i < count; ++i)
                    pool.emplace_back(worker);
            }
            catch (...)  // no thread could be started: the workers running so far stop and join
            {
                shared.force();
                for (std::thread &t : pool)
                    t.join();
                throw;
            }
            worker();
            for (std::thread &t : pool)
                t.join();
            if (failure)
                std::rethrow_exception(failure);
        }
    }  // namespace

    PortSweep::PortSweep(const MultiTargetSearch &search, std::vector<Eigen::Vector3d> ports)
      : search_(search)
      , ports_(std::move(ports))
      , visitOrder_(coarseToFine(ports_.size()))
      , done_(ports_.size(), 0)
      , improved_(search.settings().orderSearch != OrderSearch::Beam)
      , perOrder_(search.orders().size(), std::vector<double>(ports_.size(), kInfinity))
      , minimum_(ports_.size(), kInfinity)
      , chains_(ports_.size())
      , patternChains_(ports_.size())
    {
    }

    bool PortSweep::solvePort(std::size_t p, const StopRequest &stop)
    {
        // Without the exhaustive search (search.orders() empty) only the best over orders is known.
        const std::vector<std::vector<int>> &orders = search_.orders();
        if (orders.empty())
        {
            bool finished = true;
            BestChains found = search_.bestChainsOverOrders(ports_[p], stop, &finished);
            patternChains_[p] = std::move(found.pattern);
            minimum_[p] = found.best ? found.best->damage() : kInfinity;
            chains_[p] = std::move(found.best);
            return finished;
        }
        for (std::size_t o = 0; o < orders.size(); ++o)
        {
            if (stop && stop())
                return false;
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
        return true;
    }

    bool PortSweep::advance(unsigned threads, const StopRequest &stop, const Progress &progress)
    {
        const std::vector<std::size_t> pending = pendingSlots(done_);
        std::atomic<std::size_t> next{0};
        double best = bestOfDonePorts(done_, visitOrder_, minimum_);
        SharedStop shared(stop);
        const StopRequest stopNow = [&shared] { return shared(); };
        std::mutex mutex;
        auto work = [&]() {
            while (!stopNow())
            {
                const std::size_t claimed = next++;
                if (claimed >= pending.size())
                    return;
                const std::size_t slot = pending[claimed];
                const std::size_t p = visitOrder_[slot];
                const bool finished = solvePort(p, stopNow);
                std::lock_guard<std::mutex> lock(mutex);
                best = std::min(best, minimum_[p]);
                if (finished)
                {
                    done_[slot] = 1;
                    ++searched_;
                }
                if (progress)
                    progress(searched_.load(), ports_.size(), best);
            }
        };
        runOnThreads(workerCount(threads, pending.size()), work, shared);
        if (searched_.load() == ports_.size() && !improved_)
            improveBest(stopNow);
        return complete();
    }

    void PortSweep::improveBest(const StopRequest &stop)
    {
        // A stop inside the improvement keeps the unimproved chains; the next advance() redoes it.
        const std::optional<std::size_t> port = bestPort();
        std::optional<InsertionChain> best, pattern;
        if (port)
            best = search_.improveOrder(*chains_[*port], false, stop);
        if (stop && stop())
            return;
        pattern = bestPatternOverPorts();
        if (pattern)
            pattern = search_.improveOrder(*pattern, true, stop);
        if (stop && stop())
            return;
        improvedBest_ = std::move(best);
        improvedPattern_ = std::move(pattern);
        improved_ = true;
    }

    std::optional<InsertionChain> PortSweep::bestPatternOverPorts() const
    {
        std::optional<std::size_t> best;
        for (std::size_t p = 0; p < ports_.size(); ++p)
            if (patternChains_[p] && (!best || patternChains_[p]->damage() < patternChains_[*best]->damage()))
                best = p;
        return best ? patternChains_[*best] : std::nullopt;
    }

    std::optional<InsertionChain> PortSweep::bestPattern() const
    {
        return improvedPattern_ ? improvedPattern_ : bestPatternOverPorts();
    }

    std::optional<std::size_t> PortSweep::bestPort() const
    {
        std::optional<std::size_t> best;
        for (std::size_t p = 0; p < ports_.size(); ++p)
            if (chains_[p] && (!best || minimum_[p] < minimum_[*best]))
                best = p;
        return best;
    }

    std::optional<InsertionChain> PortSweep::best() const
    {
        if (improvedBest_)
            return improvedBest_;
        const std::optional<std::size_t> port = bestPort();
        return port ? chains_[*port] : std::nullopt;
    }
}  // namespace needleplan
