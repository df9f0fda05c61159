#include "core/utf8.h"

#include <fmt/format.h>

#include <algorithm>

namespace mars {

namespace {

// The length of the well-formed sequence starting at `at`, or 0 (RFC 3629, table 3-7 of
// the Unicode standard: the second byte's range depends on the first).
std::size_t sequence_length(std::string_view text, std::size_t at) {
  const auto byte = [&](std::size_t k) {
    return at + k < text.size() ? static_cast<unsigned char>(text[at + k]) : 0x100u;
  };
  const unsigned c = byte(0);
  const auto in = [](unsigned b, unsigned lo, unsigned hi) { return b >= lo && b <= hi; };
  if (c < 0x80) return 1;
  if (in(c, 0xC2, 0xDF)) return in(byte(1), 0x80, 0xBF) ? 2 : 0;
  unsigned lo = 0x80, hi = 0xBF;
  std::size_t n = 0;
  if (c == 0xE0) {
    lo = 0xA0, n = 3;
  } else if (in(c, 0xE1, 0xEC) || in(c, 0xEE, 0xEF)) {
    n = 3;
  } else if (c == 0xED) {
    hi = 0x9F, n = 3;  // not the surrogates U+D800..U+DFFF
  } else if (c == 0xF0) {
    lo = 0x90, n = 4;
  } else if (in(c, 0xF1, 0xF3)) {
    n = 4;
  } else if (c == 0xF4) {
    hi = 0x8F, n = 4;  // nothing past U+10FFFF
  } else {
    return 0;  // a continuation byte, an overlong lead (C0, C1) or F5..FF
  }
  if (!in(byte(1), lo, hi)) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (!in(byte(k), 0x80, 0xBF)) return 0;
  return n;
}

}  // namespace

std::size_t invalid_utf8_at(std::string_view text) {
  std::size_t at = 0;
  while (at < text.size()) {
    // ASCII, eight bytes at a time: almost every file is nothing else.
    while (at + 8 <= text.size()) {
      unsigned long long word = 0;
      for (int k = 0; k < 8; ++k)
        word |= static_cast<unsigned long long>(static_cast<unsigned char>(text[at + k]))
                << (8 * k);
      if (word & 0x8080808080808080ULL) break;
      at += 8;
    }
    if (at >= text.size()) break;
    const std::size_t n = sequence_length(text, at);
    if (n == 0) return at;
    at += n;
  }
  return std::string_view::npos;
}

std::string describe_invalid_utf8(std::string_view text, std::size_t at) {
  // The lead byte and the continuation bytes that follow it (at most three).
  std::size_t end = at + 1;
  while (end < text.size() && end < at + 4 &&
         (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80)
    ++end;
  std::string bytes;
  for (std::size_t k = at; k < end; ++k)
    bytes += fmt::format("{}0x{:02x}", k == at ? "" : " ", static_cast<unsigned char>(text[k]));
  return fmt::format("{} {}", end - at == 1 ? "byte" : "bytes", bytes);
}

std::string with_invalid_utf8_replaced(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t k = 0; k < text.size();) {
    const std::size_t n = sequence_length(text, k);
    if (n == 0) {
      out += '?';
      ++k;
    } else {
      out.append(text.substr(k, n));
      k += n;
    }
  }
  return out;
}

std::optional<InvalidUtf8> find_invalid_utf8(std::string_view text) {
  const std::size_t at = invalid_utf8_at(text);
  if (at == std::string_view::npos) return std::nullopt;
  InvalidUtf8 out;
  const std::size_t newline = text.rfind('\n', at);
  const std::size_t line_start = newline == std::string_view::npos ? 0 : newline + 1;
  out.line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + line_start, '\n'));
  out.column = static_cast<int>(at - line_start) + 1;
  std::size_t line_end = text.find('\n', at);
  if (line_end == std::string_view::npos) line_end = text.size();
  out.line_text = with_invalid_utf8_replaced(text.substr(line_start, line_end - line_start));
  out.message = "not UTF-8: " + describe_invalid_utf8(text, at) +
                " (mars reads UTF-8 text: its outputs are JSON, which is UTF-8)";
  return out;
}

}  // namespace mars
