// The headers (nearly) every test file includes, precompiled once for all test executables
// (tests/CMakeLists.txt). Only heavy, stable headers belong here: a mars header would make
// every test file depend on it.
#pragma once

#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>
