mars_library(NAME mars_parser DEPS mars_core)
