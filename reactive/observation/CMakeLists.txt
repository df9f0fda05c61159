mars_library(NAME mars_observation DEPS mars_tprime nlohmann_json::nlohmann_json)
