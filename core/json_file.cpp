#include "core/json_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "core/error.h"

namespace mars {

nlohmann::json parse_json_text(const std::string& text, const std::string& file) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::out_of_range& e) {
    // A number too large for a double ("1e400"): nlohmann says which, not where.
    const std::string what = e.what();
    const std::size_t quote = what.find('\'');
    const std::string number = quote == std::string::npos
                                   ? std::string()
                                   : what.substr(quote + 1, what.rfind('\'') - quote - 1);
    const std::size_t at = number.empty() ? std::string::npos : text.find(number);
    const std::size_t offset = at == std::string::npos ? 0 : at;
    const std::size_t begin = offset == 0 ? 0 : text.rfind('\n', offset - 1) + 1;
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    SourceLocation where{file,
                         1 + static_cast<int>(std::count(text.begin(), text.begin() + begin, '\n')),
                         1 + static_cast<int>(offset - begin)};
    const std::string message = fmt::format("number out of range: {}", number);
    throw InputError(where, message,
                     render_diagnostic(where, message, text.substr(begin, end - begin)));
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based and points just past the offending character.
    const std::size_t offset = std::min(text.size(), e.byte > 0 ? e.byte - 1 : 0);
    const std::size_t line_start = text.rfind('\n', offset == 0 ? 0 : offset - 1);
    const std::size_t begin = line_start == std::string::npos || offset == 0 ? 0 : line_start + 1;
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + begin, '\n'));
    const int column = 1 + static_cast<int>(offset - begin);
    // nlohmann's message: "[json.exception.parse_error.101] parse error at line 1, column 5: ..."
    const std::string what = e.what();
    const std::size_t colon = what.find(": ", what.find("parse error"));
    const std::string message =
        "not valid JSON: " + (colon == std::string::npos ? what : what.substr(colon + 2));
    SourceLocation where{file, line, column};
    throw InputError(where, message,
                     render_diagnostic(where, message, text.substr(begin, end - begin)));
  }
}

}  // namespace mars
