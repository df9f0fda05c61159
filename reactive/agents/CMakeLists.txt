mars_library(NAME mars_agents DEPS mars_sas mars_parser)
