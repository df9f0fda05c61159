// The --stream mode of `mars repair` and `mars assist`: one request a line on stdin, one
// answer a line on stdout, flushed; a bad line gets an error answer and the stream goes on.
#pragma once

#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "core/exit_code.h"

namespace mars::cli {

// Answers every non-blank line of stdin with `answer(line, where)` ("stdin line N") until
// the input ends, then exits 0; `what` names the requests in the last progress line.
ExitCode serve_json_lines(
    const std::string& command, const std::string& what,
    const std::function<nlohmann::json(const std::string& line, const std::string& where)>& answer);

}  // namespace mars::cli
