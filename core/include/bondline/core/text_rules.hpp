#pragma once
// The character rules of names and texts that clients give (mission ids,
// vehicle ids, sensor types, site names, an abort's reason), one place for the
// mission declaration, the scenario loader and the HTTP API. Lengths are in
// characters (Unicode code points of the UTF-8 text), as docs/API.md and the
// OpenAPI document state them.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace bondline {

// Code points of a UTF-8 text (a byte that does not start a sequence is not
// counted; invalid UTF-8 is caught by isValidUtf8).
std::size_t utf8Length(std::string_view text);
bool isValidUtf8(std::string_view text);
// C0 controls (NUL, TAB, CR, LF, ESC, ...), DEL and the C1 controls U+0080..U+009F.
bool hasControlCharacter(std::string_view text);

// An identifier: 1 to 64 of a-z A-Z 0-9 '_' '-' '.', and not "." or ".."
// (it is a URL path segment: /v1/missions/{id}).
bool isIdentifier(std::string_view text);
inline constexpr const char* kIdentifierRule =
    "must be 1 to 64 characters of letters, digits, '_', '-' or '.', and not '.' or '..'";

// A label (a sensor type, a site name, a reason): 1 to `max_characters`
// characters of valid UTF-8 without control characters. Nothing when it is
// one, else the reason ("must be 1 to 64 characters, got 70").
std::optional<std::string> labelProblem(std::string_view text, std::size_t max_characters);

}  // namespace bondline
