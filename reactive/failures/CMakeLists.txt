mars_library(NAME mars_failures DEPS mars_sas mars_parser nlohmann_json::nlohmann_json)
