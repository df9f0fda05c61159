mars_library(NAME mars_reactive DEPS mars_planner nlohmann_json::nlohmann_json)
