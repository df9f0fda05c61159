file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(mars ${cli_sources})
target_compile_definitions(mars PRIVATE MARS_VERSION="${PROJECT_VERSION}")
target_link_libraries(mars PRIVATE mars_reactive mars_validate CLI11::CLI11)
# A static binary starts in a few milliseconds less (no dynamic loading of libstdc++), which
# is most of the time of `mars translate` or `mars repair` on small tasks. fmt is used
# header-only (core/) because Debian ships no static libfmt.
option(MARS_STATIC_BINARY "Link the mars executable statically" ON)
if(MARS_STATIC_BINARY)
  target_link_options(mars PRIVATE -static)
endif()
