file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(mars ${cli_sources})
target_compile_definitions(mars PRIVATE MARS_VERSION="${PROJECT_VERSION}")
target_link_libraries(mars PRIVATE mars_reactive mars_validate CLI11::CLI11)
