mars_library(NAME mars_observation DEPS mars_sas nlohmann_json::nlohmann_json)
