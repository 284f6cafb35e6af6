#ifndef NEEDLEPLAN_SRC_PLAN_STRICT_JSON_H
#define NEEDLEPLAN_SRC_PLAN_STRICT_JSON_H

// Internal to the library: the one strict JSON parse of every file the library reads (problems,
// 3D Slicer markups). Not installed.

#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>

namespace needleplan::detail
{
    /** Why parseStrictJson() refused a text: one line that names the field. */
    class StrictJsonError : public std::runtime_error
    {
    public:
        using std::runtime_error::runtime_error;
    };

    /** A key or string from a file, printable on one line (control characters escaped as in JSON). */
    std::string printable(const std::string &text);

    /** The document \e text holds, as json::parse reads it, but stricter and clearer: a key that
        appears twice in one object is refused (json::parse would keep the last), and a syntax
        error or a number beyond the double range names the field where it struck ("field 'a.b':
        appears twice in the same object", "field 'x[2]': must be a finite number (...)",
        "malformed JSON at 'a': ..."), and so is a NUL byte, which would end nlohmann's input
        ("malformed JSON: a NUL byte at offset N"). Throws StrictJsonError. */
    nlohmann::json parseStrictJson(const std::string &text);
}  // namespace needleplan::detail

#endif
