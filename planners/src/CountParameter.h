#ifndef NEEDLEPLAN_PLANNERS_SRC_COUNT_PARAMETER_H
#define NEEDLEPLAN_PLANNERS_SRC_COUNT_PARAMETER_H

// Internal to the planners: a count parameter OMPL's setParam() reads strictly. Not installed.

#include <ompl/base/GenericParam.h>

#include <charconv>
#include <functional>
#include <stdexcept>
#include <string>

namespace needleplan::detail
{
    /** \e text as a whole decimal count in [\e lo, \e hi], or std::invalid_argument, which
        OMPL's setParam() takes for a refusal (it then returns false and the value stays). */
    inline unsigned countFrom(const std::string &owner, const std::string &name, const std::string &text, long long lo,
                              long long hi)
    {
        long long value = 0;
        const char *end = text.data() + text.size();
        const auto [stop, error] = std::from_chars(text.data(), end, value);
        if (error != std::errc() || stop != end || value < lo || value > hi)
            throw std::invalid_argument(owner + ": " + name + " must be a whole number between " + std::to_string(lo) +
                                        " and " + std::to_string(hi) + ", not '" + text + "'");
        return unsigned(value);
    }

    /** Declares the count parameter \e name on \e params, read by countFrom(): OMPL's own
        reading of an unsigned wraps ("-1" becomes 4294967295, "4294967296" becomes 0), which
        no setter could tell from a value in range. */
    inline void declareCountParameter(ompl::base::ParamSet &params, const std::string &owner, const std::string &name,
                                      const std::function<void(unsigned)> &set, const std::function<unsigned()> &get,
                                      long long lo, long long hi)
    {
        params.declareParam<std::string>(
            name, [=](const std::string &text) { set(countFrom(owner, name, text, lo, hi)); },
            [get] { return std::to_string(get()); });
        params[name].setRangeSuggestion(std::to_string(lo) + ":" + std::to_string(hi));
    }
}  // namespace needleplan::detail

#endif
