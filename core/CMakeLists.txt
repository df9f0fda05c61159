mars_library(NAME mars_core DEPS fmt::fmt-header-only nlohmann_json::nlohmann_json)
