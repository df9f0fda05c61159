mars_library(NAME mars_reactive DEPS mars_planner mars_validate nlohmann_json::nlohmann_json)
