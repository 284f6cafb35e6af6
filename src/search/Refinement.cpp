#include "needleplan/search/Refinement.h"

#include "needleplan/geometry/Angles.h"
#include "needleplan/search/ContinuousBound.h"

#include <boost/math/tools/minima.hpp>
#include <nlopt.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <thread>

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

        /** Where a local solve starts: a port, the order it keeps, the first-arc rotation. */
        struct Start
        {
            Eigen::Vector3d port;
            std::vector<int> order;
            double rotation{0.0};
        };

        /** The box and first steps of a subplex run, in the solve's scaled variables. */
        struct SubplexBox
        {
            std::vector<double> lower, upper, initial;
        };

        /** One run of NLopt's subplex from \e x in \e box, at most \e evaluations calls of
            \e objective: the solve's objective keeps the best point it meets, so the run
            returns nothing. Subplex stops on round-off near a kink; the best point it met stands. */
        void runSubplex(std::vector<double> x, const SubplexBox &box, unsigned evaluations, nlopt::vfunc objective,
                        void *solve)
        {
            nlopt::opt opt(nlopt::LN_SBPLX, unsigned(x.size()));
            opt.set_lower_bounds(box.lower);
            opt.set_upper_bounds(box.upper);
            opt.set_initial_step(box.initial);
            opt.set_min_objective(objective, solve);
            opt.set_maxeval(int(evaluations));
            opt.set_xtol_abs(1e-9);
            opt.set_ftol_abs(1e-13);
            double value = 0.0;
            try
            {
                opt.optimize(x, value);
            }
            catch (const std::exception &)
            {
                // NLopt's round-off stop: not a failure (the doc comment above).
            }
        }

        /** Whether a subplex restart brought the damage from \e before down to \e after (then another is tried). */
        bool restartPaid(double before, double after)
        {
            return after < before - 1e-13 * before;
        }

        /** The best chain a local solve met, and how many evaluations it made. */
        struct LocalResult
        {
            std::optional<InsertionChain> chain;
            unsigned evaluations{0};
        };

        /** One local solve by NLopt's subplex in (x, y, rotation), each measured in its grid step
            so that the simplex is well shaped; a coordinate with one grid column is held. */
        class LocalSolve
        {
        public:
            LocalSolve(const MultiTargetSearch &search, const PortGrid &ports, const Start &start, double penalty)
              : search_(search), ports_(ports), start_(start), penalty_(penalty)
            {
                const double hx = gridStep(ports.xMin, ports.xMax, ports.nx);
                const double hy = gridStep(ports.yMin, ports.yMax, ports.ny);
                step_ = {hx, hy, 2.0 * kPi / double(search.settings().rotationSamples)};
            }

            LocalResult run(unsigned evaluations, unsigned restarts)
            {
                const std::array<double, 3> lo{ports_.xMin, ports_.yMin, start_.rotation - kPi};
                const std::array<double, 3> hi{ports_.xMax, ports_.yMax, start_.rotation + kPi};
                const std::array<double, 3> at{start_.port.x(), start_.port.y(), start_.rotation};
                SubplexBox box{std::vector<double>(3), std::vector<double>(3), std::vector<double>(3)};
                for (int c = 0; c < 3; ++c)
                {
                    const bool held = !(step_[c] > 0.0);
                    box.lower[c] = held ? 0.0 : (lo[c] - at[c]) / step_[c];
                    box.upper[c] = held ? 0.0 : (hi[c] - at[c]) / step_[c];
                    // Half a grid step; NLopt refuses a zero step even where the bounds hold
                    // the coordinate (lower = upper), so a held one gets a unit step it cannot take.
                    box.initial[c] = held ? 1.0 : 0.5;
                }
                // Subplex stalls where a feasibility edge or a switch of the chain's turning
                // points folds the objective: each restart starts a fresh simplex at the best
                // point so far, until one brings nothing.
                bestX_.assign(3, 0.0);
                for (unsigned round = 0; round <= restarts; ++round)
                {
                    const double before = best_.chain ? best_.chain->damage() : penalty_;
                    runSubplex(bestX_, box, evaluations, &LocalSolve::objective, this);
                    if (!restartPaid(before, best_.chain ? best_.chain->damage() : penalty_))
                        break;
                }
                return std::move(best_);
            }

        private:
            static double objective(const std::vector<double> &x, std::vector<double> &, void *data)
            {
                return static_cast<LocalSolve *>(data)->evaluate(x);
            }

            double evaluate(const std::vector<double> &x)
            {
                ++best_.evaluations;
                const Eigen::Vector3d port(start_.port.x() + x[0] * step_[0], start_.port.y() + x[1] * step_[1],
                                           ports_.z);
                // The turning points are re-chosen at every trial: the objective is the least
                // damage of the order there, continuous where the chain's choice switches.
                std::optional<InsertionChain> chain =
                    search_.bestChainAt(port, start_.order, start_.rotation + x[2] * step_[2]);
                if (!chain)
                    return penalty_;
                const double damage = chain->damage();
                if (!best_.chain || damage < best_.chain->damage())
                {
                    best_.chain = std::move(chain);
                    bestX_ = x;
                }
                return damage;
            }

            const MultiTargetSearch &search_;
            const PortGrid &ports_;
            const Start &start_;
            const double penalty_;
            std::array<double, 3> step_{};
            LocalResult best_;
            std::vector<double> bestX_;
        };

        /** Runs \e count jobs on up to \e threads threads (0: one per hardware thread); the first
            exception is rethrown once every worker has joined. Each job writes only its own
            slot, so the results do not depend on the thread count. */
        template <class Job>
        void inParallel(std::size_t count, unsigned threads, const Job &job)
        {
            std::atomic<std::size_t> next{0};
            std::exception_ptr failure;
            std::mutex failureMutex;
            auto work = [&] {
                try
                {
                    for (std::size_t i = next++; i < count; i = next++)
                        job(i);
                }
                catch (...)
                {
                    const std::lock_guard<std::mutex> lock(failureMutex);
                    failure = failure ? failure : std::current_exception();
                    next = count;
                }
            };
            const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
            const std::size_t used = std::min<std::size_t>(count, threads == 0 ? hardware : threads);
            std::vector<std::thread> workers;
            for (std::size_t t = 1; t < used; ++t)
                workers.emplace_back(work);
            work();
            for (std::thread &w : workers)
                w.join();
            if (failure)
                std::rethrow_exception(failure);
        }

        /** The least damage of \e order over a lattice of \e n points per axis spanning one grid
            step either side of \e centre's port in x and y (inside the rectangle) and one
            rotation step either side of its rotation. A start the simplex cannot reach by
            itself: where the optimum sits on a feasibility edge, the penalty's cliff stops the
            simplex short, while a lattice point lands past it. */
        LocalResult bestOfLattice(const MultiTargetSearch &search, const PortGrid &ports, const InsertionChain &centre,
                                  unsigned n, unsigned threads)
        {
            LocalResult result;
            if (n < 2)
                return result;
            const std::array<double, 3> step{gridStep(ports.xMin, ports.xMax, ports.nx),
                                             gridStep(ports.yMin, ports.yMax, ports.ny),
                                             2.0 * kPi / double(search.settings().rotationSamples)};
            std::vector<std::optional<InsertionChain>> chains(std::size_t(n) * n * n);
            inParallel(chains.size(), threads, [&](std::size_t index) {
                const std::array<std::size_t, 3> at{index % n, index / n % n, index / n / n};
                std::array<double, 3> v{centre.port.x(), centre.port.y(), centre.rotation};
                for (int c = 0; c < 3; ++c)
                    v[c] += step[c] * (-1.0 + 2.0 * double(at[c]) / double(n - 1));
                if (v[0] < ports.xMin || v[0] > ports.xMax || v[1] < ports.yMin || v[1] > ports.yMax)
                    return;
                chains[index] = search.bestChainAt(Eigen::Vector3d(v[0], v[1], ports.z), centre.order, v[2]);
            });
            result.evaluations = unsigned(chains.size());
            for (std::optional<InsertionChain> &chain : chains)
                if (chain && (!result.chain || chain->damage() < result.chain->damage()))
                    result.chain = std::move(chain);
            return result;
        }

        /** A compass search from \e start in its order: the 26 moves to the corners, edges and
            faces of a cube of the current step about the best point are all tried, the best valid
            improvement taken (ties to the first move, so it is fixed); with none, the step
            halves, down to \e finest grid steps or until \e evaluations are spent. Only valid
            chains are ever accepted, so it walks along a feasibility edge the simplex stalls at,
            never across it. */
        LocalResult compassSearch(const MultiTargetSearch &search, const PortGrid &ports, const InsertionChain &start,
                                  double initial, double finest, unsigned evaluations)
        {
            LocalResult result;
            result.chain = start;
            const std::array<double, 3> unit{gridStep(ports.xMin, ports.xMax, ports.nx),
                                             gridStep(ports.yMin, ports.yMax, ports.ny),
                                             2.0 * kPi / double(search.settings().rotationSamples)};
            Point best{start.port.x(), start.port.y(), start.rotation};
            for (double scale = initial; scale >= finest && result.evaluations < evaluations;)
            {
                std::optional<InsertionChain> move;
                Point moveTo{};
                for (int i = -1; i <= 1; ++i)
                    for (int j = -1; j <= 1; ++j)
                        for (int k = -1; k <= 1; ++k)
                        {
                            const std::array<int, 3> dir{i, j, k};
                            Point trial = best;
                            bool moved = false, held = false;
                            for (int c = 0; c < 3; ++c)
                                if (dir[c] != 0)
                                {
                                    trial[c] += dir[c] * scale * unit[c];
                                    moved = true;
                                    held = held || !(unit[c] > 0.0);  // a coordinate of one grid column
                                }
                            const bool outside = trial[0] < ports.xMin || trial[0] > ports.xMax ||
                                                 trial[1] < ports.yMin || trial[1] > ports.yMax;
                            if (!moved || held || outside || result.evaluations >= evaluations)
                                continue;
                            ++result.evaluations;
                            auto chain = search.bestChainAt(Eigen::Vector3d(trial[0], trial[1], ports.z), start.order,
                                                            trial[2]);
                            const double bar = move ? move->damage() : result.chain->damage();
                            if (chain && chain->damage() < bar)
                            {
                                move = std::move(chain);
                                moveTo = trial;
                            }
                        }
                if (move)
                {
                    result.chain = std::move(move);
                    best = moveTo;
                }
                else
                    scale *= 0.5;
            }
            return result;
        }

        /** The distance from \e p to the whole circle of \e arc. */
        double distanceToCircle(const Arc &arc, const Eigen::Vector3d &p)
        {
            const Eigen::Vector3d rel = p - arc.center;
            const double z = rel.dot(arc.normal());
            const double rho = (rel - z * arc.normal()).norm();
            return std::hypot(rho - arc.radius, z);
        }

        /** The indices of the waypoints of \e search that aim \e chain's intermediate turns: each
            arc that ends at a turn lies on a circle through the waypoint it was aimed at (it is
            cut from the arc to the waypoint, extended along its circle), to the turning points'
            round-off. */
        std::vector<std::size_t> aimingWaypoints(const MultiTargetSearch &search, const InsertionChain &chain)
        {
            const std::vector<Eigen::Vector3d> &waypoints = search.settings().waypoints;
            std::vector<std::size_t> used;
            for (std::size_t w = 0; w < waypoints.size(); ++w)
                for (const ChainArc &arc : chain.arcs)
                    if (arc.target < 0 && distanceToCircle(arc.arc, waypoints[w]) <= 1e-8 * search.radius())
                    {
                        used.push_back(w);
                        break;
                    }
            return used;
        }

        /** The least distance from waypoint \e w to another of \e waypoints on its plane: the
            waypoint grid's step, the scale a waypoint moves by. */
        double waypointSpacing(const std::vector<Eigen::Vector3d> &waypoints, std::size_t w)
        {
            double nearest = std::numeric_limits<double>::infinity();
            for (std::size_t v = 0; v < waypoints.size(); ++v)
                if (v != w && waypoints[v].z() == waypoints[w].z())
                    nearest = std::min(nearest, (waypoints[v] - waypoints[w]).norm());
            return std::isfinite(nearest) ? nearest : 0.0;
        }

        /** A subplex over the port (x, y), the first-arc rotation and further variables, each in
            its own step, from \e start (x = 0): a trial is whatever chain \e trialAt gives for
            the port, the rotation and the further variables; restarted from the best point
            while it improves, within a number of evaluations. Only a valid chain with less
            damage than the best so far is kept. */
        class ExtendedSolve
        {
        public:
            /** The further variables' steps and bounds (in steps); trialAt(port, rotation, values). */
            using Trial = std::function<std::optional<InsertionChain>(const Eigen::Vector3d &, double,
                                                                      const std::vector<double> &)>;

            /** \e withRotation false holds the rotation (a trial that has no family of first arcs). */
            ExtendedSolve(const MultiTargetSearch &search, const PortGrid &ports, const InsertionChain &start,
                          bool withRotation, std::vector<double> steps, double bound, Trial trialAt)
              : ports_(ports), start_(start), trialAt_(std::move(trialAt)), penalty_(10.0 * start.damage() + 1.0)
            {
                step_ = {gridStep(ports.xMin, ports.xMax, ports.nx), gridStep(ports.yMin, ports.yMax, ports.ny),
                         withRotation ? 2.0 * kPi / double(search.settings().rotationSamples) : 0.0};
                step_.insert(step_.end(), steps.begin(), steps.end());
                bound_ = bound;
                best_.chain = start;
            }

            LocalResult run(unsigned evaluations)
            {
                const std::size_t n = step_.size();
                SubplexBox box{std::vector<double>(n), std::vector<double>(n), std::vector<double>(n)};
                const std::array<double, 3> lo{ports_.xMin, ports_.yMin, start_.rotation - kPi};
                const std::array<double, 3> hi{ports_.xMax, ports_.yMax, start_.rotation + kPi};
                const std::array<double, 3> at{start_.port.x(), start_.port.y(), start_.rotation};
                for (std::size_t c = 0; c < n; ++c)
                {
                    const bool held = !(step_[c] > 0.0);
                    // The port stays in its rectangle; a further variable within its bound.
                    box.lower[c] = held ? 0.0 : (c < 3 ? (lo[c] - at[c]) / step_[c] : -bound_);
                    box.upper[c] = held ? 0.0 : (c < 3 ? (hi[c] - at[c]) / step_[c] : bound_);
                    box.initial[c] = 0.25;  // NLopt refuses a zero step; equal bounds hold the variable
                }
                bestX_.assign(n, 0.0);
                while (best_.evaluations < evaluations)
                {
                    const double before = best_.chain->damage();
                    runSubplex(bestX_, box, evaluations - best_.evaluations, &ExtendedSolve::objective, this);
                    if (!restartPaid(before, best_.chain->damage()))
                        break;
                }
                return std::move(best_);
            }

        private:
            static double objective(const std::vector<double> &x, std::vector<double> &, void *data)
            {
                return static_cast<ExtendedSolve *>(data)->evaluate(x);
            }

            double evaluate(const std::vector<double> &x)
            {
                ++best_.evaluations;
                std::vector<double> values(x.size() - 3);
                for (std::size_t c = 3; c < x.size(); ++c)
                    values[c - 3] = x[c] * step_[c];
                const Eigen::Vector3d port(start_.port.x() + x[0] * step_[0], start_.port.y() + x[1] * step_[1],
                                           ports_.z);
                std::optional<InsertionChain> chain = trialAt_(port, start_.rotation + x[2] * step_[2], values);
                if (!chain)
                    return penalty_;
                const double damage = chain->damage();
                if (damage < best_.chain->damage())
                {
                    best_.chain = std::move(chain);
                    bestX_ = x;
                }
                return damage;
            }

            const PortGrid &ports_;
            const InsertionChain &start_;
            const Trial trialAt_;
            const double penalty_;
            double bound_{0.0};
            std::vector<double> step_;
            LocalResult best_;
            std::vector<double> bestX_;
        };

        /** The settings a trial search of the later stages runs with: \e search's, on one thread. */
        SearchSettings trialSettings(const MultiTargetSearch &search)
        {
            SearchSettings settings = search.settings();
            settings.threads = 1;
            settings.progress = {};
            return settings;
        }

        /** The starts: the coordinate descent's result, then the \e perOrder best cells of each
            order's map with their best rotation. */
        std::vector<Start> startsFor(const MultiTargetSearch &search, const SearchedCells &cells, const PortGrid &ports,
                                     const InsertionChain &gridBest, const InsertionChain &descended, unsigned perOrder)
        {
            std::vector<Start> starts{{descended.port, descended.order, descended.rotation}};
            // The grid optimum's eight neighbouring cells in its order: a neighbour's basin may
            // reach past the optimum's own, behind a blocked strip the descent cannot cross.
            const double hx = gridStep(ports.xMin, ports.xMax, ports.nx);
            const double hy = gridStep(ports.yMin, ports.yMax, ports.ny);
            for (int i = -1; i <= 1; ++i)
                for (int j = -1; j <= 1; ++j)
                {
                    const Eigen::Vector3d port = gridBest.port + Eigen::Vector3d(i * hx, j * hy, 0.0);
                    const bool inside = port.x() >= ports.xMin && port.x() <= ports.xMax && port.y() >= ports.yMin &&
                                        port.y() <= ports.yMax;
                    if ((i != 0 || j != 0) && inside && (hx > 0.0 || i == 0) && (hy > 0.0 || j == 0))
                        if (const auto chain = search.bestChain(port, gridBest.order))
                            starts.push_back({chain->port, chain->order, chain->rotation});
                }
            for (std::size_t o = 0; o < cells.orders.size() && o < cells.perOrder.size(); ++o)
            {
                const std::vector<double> &map = cells.perOrder[o];
                std::vector<std::size_t> ranked(std::min(map.size(), cells.ports.size()));
                std::iota(ranked.begin(), ranked.end(), std::size_t(0));
                // The cheapest cells first; ties to the lower index, so the starts are fixed.
                std::stable_sort(ranked.begin(), ranked.end(),
                                 [&map](std::size_t a, std::size_t b) { return map[a] < map[b]; });
                for (std::size_t k = 0; k < ranked.size() && k < perOrder && std::isfinite(map[ranked[k]]); ++k)
                    if (const auto chain = search.bestChain(cells.ports[ranked[k]], cells.orders[o]))
                        starts.push_back({chain->port, chain->order, chain->rotation});
            }
            return starts;
        }
    }  // namespace

    Refinement refineGridOptimum(const MultiTargetSearch &search, const SearchResult &grid, const PortGrid &ports,
                                 const RefinementSettings &settings)
    {
        if (!grid.best)
            throw std::invalid_argument("refineGridOptimum: the grid has no plan to refine");
        SearchedCells cells;
        for (std::size_t p = 0; p < ports.size(); ++p)
            cells.ports.push_back(ports.port(p));
        cells.orders = grid.maps.orders;
        cells.perOrder = grid.maps.perOrder;
        return refineGridOptimum(search, *grid.best, cells, ports, settings);
    }

    Refinement refineGridOptimum(const MultiTargetSearch &search, const InsertionChain &gridBest,
                                 const SearchedCells &cells, const PortGrid &ports, const RefinementSettings &settings)
    {
        Refinement result = refineChain(search, gridBest, ports);
        const std::vector<Start> starts =
            startsFor(search, cells, ports, gridBest, result.chain, settings.startsPerOrder);
        const double penalty = 10.0 * result.gridDamage + 1.0;
        std::vector<LocalResult> solved(starts.size());
        inParallel(starts.size(), settings.threads, [&](std::size_t i) {
            LocalSolve solve(search, ports, starts[i], penalty);
            solved[i] = solve.run(settings.evaluationsPerStart, settings.restarts);
        });
        // The polish: the compass search from the best simplex result and from the best point
        // of a small lattice about the grid optimum, in parallel; each only ever improves.
        const InsertionChain *simplexBest = &result.chain;
        for (const LocalResult &local : solved)
            if (local.chain && local.chain->damage() < simplexBest->damage())
                simplexBest = &*local.chain;
        LocalResult lattice = bestOfLattice(search, ports, gridBest, settings.latticePoints, settings.threads);
        std::vector<const InsertionChain *> polishFrom{simplexBest};
        if (lattice.chain)
            polishFrom.push_back(&*lattice.chain);
        const double initial = settings.latticePoints > 1 ? 1.0 / double(settings.latticePoints - 1) : 0.5;
        std::vector<LocalResult> polished(polishFrom.size());
        inParallel(polishFrom.size(), settings.threads, [&](std::size_t i) {
            polished[i] = compassSearch(search, ports, *polishFrom[i], initial, settings.finestStep,
                                        4 * settings.evaluationsPerStart);
        });
        solved.push_back(std::move(lattice));
        for (LocalResult &local : polished)
            solved.push_back(std::move(local));
        for (LocalResult &local : solved)
        {
            result.evaluations += local.evaluations;
            if (local.chain && local.chain->damage() < result.refinedDamage)
            {
                result.refinedDamage = local.chain->damage();
                result.chain = std::move(*local.chain);
            }
        }
        result = refineWaypoints(search, ports, std::move(result), settings.stageEvaluations);
        result = refineEntryHeading(search, ports, std::move(result), settings.stageEvaluations);
        const SearchSettings &searched = search.settings();
        if (settings.certificateCells > 0 && searched.steering == Steering::ConstantCurvature &&
            !searched.entryHeading && searched.maxIntermediateTurns == 0)
        {
            ContinuousBoundSettings budget;
            budget.maxCells = settings.certificateCells;
            const ContinuousBound bound =
                continuousLowerBound(search.radius(), search.targets(), ports, result.refinedDamage, budget);
            result.certified = true;
            result.lowerBound = bound.lowerBound;
            result.boundCells = bound.cells;
            result.boundClosed = bound.closed;
        }
        return result;
    }

    Refinement refineWaypoints(const MultiTargetSearch &search, const PortGrid &ports, Refinement refined,
                               unsigned evaluations)
    {
        const InsertionChain start = refined.chain;
        const std::vector<std::size_t> moved = aimingWaypoints(search, start);
        if (moved.empty() || evaluations == 0)
            return refined;
        const std::vector<Eigen::Vector3d> &grid = search.settings().waypoints;
        std::vector<double> steps;
        for (std::size_t w : moved)
            steps.insert(steps.end(), 2, waypointSpacing(grid, w));
        // Each moved waypoint within two of its grid's steps; the trial has only them.
        ExtendedSolve solve(search, ports, start, true, steps, 2.0,
                            [&](const Eigen::Vector3d &port, double rotation, const std::vector<double> &values) {
                                SearchSettings settings = trialSettings(search);
                                settings.waypoints.clear();
                                for (std::size_t k = 0; k < moved.size(); ++k)
                                {
                                    const Eigen::Vector3d shift(values[2 * k], values[2 * k + 1], 0.0);
                                    settings.waypoints.push_back(grid[moved[k]] + shift);
                                }
                                const MultiTargetSearch trial(search.radius(), search.targets(), search.validator(),
                                                              settings);
                                return trial.bestChainAt(port, start.order, rotation);
                            });
        LocalResult local = solve.run(evaluations);
        refined.evaluations += local.evaluations;
        if (local.chain && local.chain->damage() < refined.refinedDamage)
        {
            refined.refinedDamage = local.chain->damage();
            refined.chain = std::move(*local.chain);
            refined.movedWaypoints = unsigned(moved.size());
        }
        return refined;
    }

    Refinement refineEntryHeading(const MultiTargetSearch &search, const PortGrid &ports, Refinement refined,
                                  unsigned evaluations)
    {
        const SearchSettings &searched = search.settings();
        if (searched.steering != Steering::BoundedCurvature || searched.entryHeading || evaluations == 0 ||
            refined.chain.arcs.empty())
            return refined;
        const InsertionChain start = refined.chain;
        // The heading turns about two axes across it, by up to two rotation steps each.
        const Eigen::Vector3d heading = start.arcs.front().arc.e2;
        const Eigen::Vector3d across1 = heading.unitOrthogonal();
        const Eigen::Vector3d across2 = heading.cross(across1);
        const double step = 2.0 * kPi / double(searched.rotationSamples);
        ExtendedSolve solve(search, ports, start, false, {step, step}, 2.0,
                            [&](const Eigen::Vector3d &port, double, const std::vector<double> &values) {
                                SearchSettings settings = trialSettings(search);
                                const Eigen::Vector3d tilted =
                                    heading + std::tan(values[0]) * across1 + std::tan(values[1]) * across2;
                                settings.entryHeading = tilted.normalized();
                                const MultiTargetSearch trial(search.radius(), search.targets(), search.validator(),
                                                              settings);
                                return trial.bestChainAt(port, start.order, 0.0);
                            });
        LocalResult local = solve.run(evaluations);
        refined.evaluations += local.evaluations;
        if (local.chain && local.chain->damage() < refined.refinedDamage)
        {
            refined.refinedDamage = local.chain->damage();
            refined.chain = std::move(*local.chain);
            refined.headingRefined = true;
        }
        return refined;
    }

    double Refinement::gapPercent() const
    {
        if (!certified)
            return std::numeric_limits<double>::quiet_NaN();
        return lowerBound > 0.0 ? 100.0 * (refinedDamage - lowerBound) / lowerBound
                                : std::numeric_limits<double>::infinity();
    }

    Refinement refineChain(const MultiTargetSearch &search, const InsertionChain &gridBest, const PortGrid &ports,
                           unsigned rounds)
    {
        Refinement result;
        result.chain = gridBest;
        result.gridDamage = result.refinedDamage = gridBest.damage();
        const std::array<double, 3> lo{ports.xMin, ports.yMin, -1e300};
        const std::array<double, 3> hi{ports.xMax, ports.yMax, 1e300};
        std::array<double, 3> step{gridStep(ports.xMin, ports.xMax, ports.nx),
                                   gridStep(ports.yMin, ports.yMax, ports.ny), 2.0 * kPi / 360.0};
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
