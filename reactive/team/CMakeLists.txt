mars_library(NAME mars_team DEPS mars_repair mars_transport)
