mars_library(NAME mars_planner DEPS mars_sas nlohmann_json::nlohmann_json)
