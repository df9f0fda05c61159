mars_library(NAME mars_planner DEPS mars_sas nlohmann_json::nlohmann_json)
# The temporal planner (planner/temporal/): part of the same library, in a folder of its own.
file(GLOB mars_planner_temporal CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/temporal/*.cpp)
target_sources(mars_planner PRIVATE ${mars_planner_temporal})
