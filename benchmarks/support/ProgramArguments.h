// The benchmark programs' command lines: positional arguments checked strictly, and every error
// (a bad argument, an unreadable problem, a failed search) one line on stderr and exit status 1.
#ifndef NEEDLEPLAN_BENCHMARKS_PROGRAM_ARGUMENTS_H
#define NEEDLEPLAN_BENCHMARKS_PROGRAM_ARGUMENTS_H

#include <charconv>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace benchmark_support
{
    /** \brief A command line the program cannot run: the message names the argument. */
    struct UsageError : std::runtime_error
    {
        UsageError(const std::string &message, std::string usageLine)
          : std::runtime_error(message), usage(std::move(usageLine))
        {
        }
        std::string usage;
    };

    /** \brief -h or --help: the caller prints the usage and exits with success. */
    struct HelpRequested
    {
        std::string usage;
    };

    /** \brief A program's optional positional arguments, by name (e.g. "REPEATS"), in order. */
    class PositionalArguments
    {
    public:
        /** Throws HelpRequested on -h or --help, UsageError on an option (anything starting with
            '-') or more arguments than \e names. */
        PositionalArguments(const char *program, int argc, char **argv, std::vector<std::string> names,
                            std::size_t required = 0)
          : names_(std::move(names))
        {
            usage_ = std::string("usage: ") + program;
            for (std::size_t i = 0; i < names_.size(); ++i)
                usage_ += i < required ? " " + names_[i] : " [" + names_[i] + "]";
            for (int i = 1; i < argc; ++i)
                values_.emplace_back(argv[i]);
            for (const std::string &value : values_)
                if (value == "-h" || value == "--help")
                    throw HelpRequested{usage_};
            for (const std::string &value : values_)
                if (!value.empty() && value[0] == '-')
                    throw UsageError("unknown option '" + value + "'", usage_);
            if (values_.size() > names_.size())
                throw UsageError("unexpected argument '" + values_[names_.size()] + "'", usage_);
            if (values_.size() < required)
                throw UsageError("missing " + names_[values_.size()], usage_);
        }

        /** The \e i-th argument, or \e fallback if it was not given. */
        std::string text(std::size_t i, const std::string &fallback) const
        {
            return i < values_.size() ? values_[i] : fallback;
        }

        /** The \e i-th argument as a whole number of at least \e least, or \e fallback. */
        long count(std::size_t i, long fallback, long least) const
        {
            if (i >= values_.size())
                return fallback;
            const std::string &value = values_[i];
            long parsed = 0;
            const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), parsed);
            if (error != std::errc() || end != value.data() + value.size() || parsed < least)
                throw UsageError(names_[i] + ": expected a whole number of at least " + std::to_string(least) +
                                     ", got '" + value + "'",
                                 usage_);
            return parsed;
        }

    private:
        std::vector<std::string> names_;
        std::vector<std::string> values_;
        std::string usage_;
    };

    /** \brief Runs \e body(argc, argv) and returns its exit status; a usage error, or any
        exception, becomes "program: message" on stderr (and the usage) and status 1. */
    template <class Body>
    int guardedMain(const char *program, int argc, char **argv, Body body)
    {
        try
        {
            return body(argc, argv);
        }
        catch (const HelpRequested &help)
        {
            std::printf("%s\n", help.usage.c_str());
            return 0;
        }
        catch (const UsageError &error)
        {
            std::fprintf(stderr, "%s: %s\n%s\n", program, error.what(), error.usage.c_str());
            return 1;
        }
        catch (const std::exception &error)
        {
            std::fprintf(stderr, "%s: %s\n", program, error.what());
            return 1;
        }
    }
}  // namespace benchmark_support

#endif
