# Plan validation at the PDDL level, independent of the SAS+ translation on purpose:
# it must catch translation and search bugs, so it may not share their code.
mars_library(NAME mars_validate DEPS mars_parser nlohmann_json::nlohmann_json)
