// Parsing the JSON files mars reads (plan.json, observed states, ts.json), with one kind of
// error for malformed JSON: file:line:column, the line and a caret, exit 31.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

namespace mars {

// Throws InputError naming `file` and the line and column where the JSON breaks.
nlohmann::json parse_json_text(const std::string& text, const std::string& file);

}  // namespace mars
