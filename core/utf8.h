// Whether text is UTF-8. Every file mars writes is JSON, and JSON is UTF-8: a name read from
// PDDL, output.sas or a plan that is not UTF-8 could be read but never written back (the
// JSON writer refuses it, issue 24). So the readers of text refuse such bytes where they
// read them, naming the place, as any other bad input.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace mars {

// The offset of the first byte that does not start (or continue) a well-formed UTF-8
// sequence (RFC 3629: no overlong forms, no surrogates, nothing past U+10FFFF), or npos
// when all of `text` is UTF-8.
std::size_t invalid_utf8_at(std::string_view text);

// "byte 0xff" or "bytes 0xe2 0x82": the ill-formed sequence at `at`, for messages.
std::string describe_invalid_utf8(std::string_view text, std::size_t at);

// `text` with each byte of a sequence that is not UTF-8 replaced by '?': a source line
// quoted in a message stays text.
std::string with_invalid_utf8_replaced(std::string_view text);

// Where the first byte that is not UTF-8 is, for a reader's error: 1-based line and column
// (in bytes, as every mars location), the line (its bad bytes shown as '?', so that the
// message itself is text) and "not UTF-8: byte 0xff".
struct InvalidUtf8 {
  int line = 0;
  int column = 0;
  std::string line_text;
  std::string message;
};
std::optional<InvalidUtf8> find_invalid_utf8(std::string_view text);

}  // namespace mars
