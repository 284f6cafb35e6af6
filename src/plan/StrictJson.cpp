#include "StrictJson.h"

#include <cstdio>
#include <set>
#include <utility>
#include <vector>

namespace needleplan::detail
{
    namespace
    {
        using nlohmann::json;

        /** Builds the document from nlohmann::json's SAX events (its public json_sax interface),
            tracking where in the document it is, so that errors the parser itself raises
            (syntax, a number overflowing to infinity) name the field too, and refusing a key
            that appears twice in one object. */
        class DocumentReader final : public nlohmann::json_sax<json>
        {
        public:
            explicit DocumentReader(json &document) : document_(document)
            {
            }

            bool null() override
            {
                return value(nullptr);
            }
            bool boolean(bool v) override
            {
                return value(v);
            }
            bool number_integer(number_integer_t v) override
            {
                return value(v);
            }
            bool number_unsigned(number_unsigned_t v) override
            {
                return value(v);
            }
            bool number_float(number_float_t v, const string_t &) override
            {
                return value(v);
            }
            bool string(string_t &v) override
            {
                return value(std::move(v));
            }
            bool binary(binary_t &v) override  // never sent for JSON text; kept for completeness
            {
                return value(std::move(v));
            }
            bool start_object(std::size_t) override
            {
                countElement();
                json &object = place(json::object());
                frames_.push_back({&object, false, "", 0, {}});
                return true;
            }
            bool key(string_t &k) override
            {
                frames_.back().key = k;
                // A repeated key would silently replace the first value: a typo must not pass.
                if (!frames_.back().keys.insert(k).second)
                    throw StrictJsonError("field '" + printable(pendingPath()) + "': appears twice in the same object");
                return true;
            }
            bool end_object() override
            {
                frames_.pop_back();
                return true;
            }
            bool start_array(std::size_t) override
            {
                countElement();
                json &array = place(json::array());
                frames_.push_back({&array, true, "", 0, {}});
                return true;
            }
            bool end_array() override
            {
                frames_.pop_back();
                return true;
            }
            bool parse_error(std::size_t, const std::string &, const json::exception &ex) override
            {
                std::string what = ex.what();
                const auto bracket = what.find("] ");
                if (bracket != std::string::npos)
                    what = what.substr(bracket + 2);  // drop "[json.exception.parse_error.101] "
                const std::string where = printable(pendingPath());  // a key may hold a newline
                if (ex.id == 406)  // out_of_range.406: a number beyond the double range
                    throw StrictJsonError("field '" + where + "': must be a finite number (" + what + ")");
                throw StrictJsonError("malformed JSON" + (where.empty() ? std::string() : " at '" + where + "'") +
                                   ": " + what);
            }

        private:
            /** An open object or array. */
            struct Frame
            {
                json *value;                 // in the document
                bool array;
                std::string key;             // of an object, the last one read
                std::size_t count;           // of an array, the elements begun so far
                std::set<std::string> keys;  // of an object, seen so far
            };

            template <class Value>
            bool value(Value &&v)
            {
                countElement();
                place(json(std::forward<Value>(v)));
                return true;
            }

            /** Puts \e v where the document is being read: the root, the next element of the
                open array, or the member of the open object under the last key. The value stays
                where it is while it is open: an array only grows after its element closes, and
                an object's members do not move when others are added. */
            json &place(json &&v)
            {
                if (frames_.empty())
                {
                    document_ = std::move(v);
                    return document_;
                }
                Frame &open = frames_.back();
                if (open.array)
                {
                    open.value->push_back(std::move(v));
                    return open.value->back();
                }
                json &member = (*open.value)[open.key];
                member = std::move(v);
                return member;
            }

            /** Counts a value as the next element of the array it is in. */
            void countElement()
            {
                if (!frames_.empty() && frames_.back().array)
                    ++frames_.back().count;
            }

            /** Path of the value being read when the error struck. */
            std::string pendingPath() const
            {
                // An enclosing array's open element is its last counted one; the innermost
                // array's pending element has not been counted yet.
                std::string path;
                for (std::size_t i = 0; i < frames_.size(); ++i)
                {
                    const Frame &f = frames_[i];
                    if (f.array)
                        path += "[" + std::to_string(i + 1 == frames_.size() ? f.count : f.count - 1) + "]";
                    else if (!f.key.empty())
                        path += (path.empty() ? "" : ".") + f.key;
                }
                return path;
            }

            json &document_;
            std::vector<Frame> frames_;
        };
    }  // namespace

    std::string printable(const std::string &text)
    {
        const std::string quoted = json(text).dump();  // escapes newlines and control characters
        // and, as \uXXXX, the marks that reorder the rest of a terminal's line (U+200E, U+200F,
        // U+202A to U+202E, U+2066 to U+2069): the one line an error is stays as written.
        std::string out;
        for (std::size_t i = 1; i + 1 < quoted.size(); ++i)
        {
            const unsigned char a = quoted[i], b = i + 2 < quoted.size() ? quoted[i + 1] : 0,
                                c = i + 3 < quoted.size() ? quoted[i + 2] : 0;
            const bool mark = a == 0xE2 && ((b == 0x80 && (c == 0x8E || c == 0x8F || (c >= 0xAA && c <= 0xAE))) ||
                                            (b == 0x81 && c >= 0xA6 && c <= 0xA9));
            if (!mark)
            {
                out += quoted[i];
                continue;
            }
            const unsigned code = 0x2000u | ((b & 0x3Fu) << 6) | (c & 0x3Fu);
            char escaped[8];
            std::snprintf(escaped, sizeof escaped, "\\u%04X", code);
            out += escaped;
            i += 2;
        }
        return out;
    }

    json parseStrictJson(const std::string &text)
    {
        // nlohmann's lexer takes a NUL byte for the end of the input: what follows would be
        // dropped unread.
        if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
            throw StrictJsonError("malformed JSON: a NUL byte at offset " + std::to_string(nul));
        json document;
        DocumentReader reader(document);
        json::sax_parse(text, &reader);
        return document;
    }
}  // namespace needleplan::detail
