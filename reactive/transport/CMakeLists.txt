mars_library(NAME mars_transport DEPS mars_core nlohmann_json::nlohmann_json)
