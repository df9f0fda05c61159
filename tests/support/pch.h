// The headers (nearly) every test file includes, precompiled once for all test executables
// (tests/CMakeLists.txt). Only heavy, stable headers belong here: a mars header would make
// every test file depend on it.
#pragma once

#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
