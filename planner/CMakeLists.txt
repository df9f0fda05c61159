mars_library(NAME mars_planner DEPS mars_sas)
