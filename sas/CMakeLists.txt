mars_library(NAME mars_sas DEPS mars_parser nlohmann_json::nlohmann_json)
