mars_library(NAME mars_tprime DEPS mars_agents mars_failures mars_planner nlohmann_json::nlohmann_json)
