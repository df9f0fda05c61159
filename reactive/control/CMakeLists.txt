mars_library(NAME mars_control DEPS mars_execution mars_validate)
