mars_library(NAME mars_execution DEPS mars_team mars_transport mars_validate)
