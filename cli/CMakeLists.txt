file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(mars ${cli_sources})
target_compile_definitions(mars PRIVATE MARS_VERSION="${PROJECT_VERSION}")
target_link_libraries(mars PRIVATE mars_control CLI11::CLI11)
if(TARGET mars_net)
  target_link_libraries(mars PRIVATE mars_net)
endif()
# CLI11 is header-only: each file that adds options compiles most of it again (about 15 s
# of optimised code each). Two unity batches compile it twice instead of ten times, and
# touching one command still rebuilds only its batch.
set_target_properties(mars PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 5)
# A static binary starts in a few milliseconds less (no dynamic loading of libstdc++), which
# is most of the time of `mars translate` or `mars repair` on small tasks. fmt is compiled
# into mars_core (core/fmt_library.cpp) because Debian ships no static libfmt.
option(MARS_STATIC_BINARY "Link the mars executable statically" ON)
if(MARS_STATIC_BINARY AND TARGET mars_net)
  # With MQTT, libmosquitto is dlopen()ed by the first MQTT client (net/mosquitto_api.h),
  # which a -static binary cannot do safely (the library would bring a second, shared
  # glibc): glibc stays shared and only the C++ and GCC runtimes are linked in. mars does
  # not link libmosquitto, so a command without --broker does not load it nor the libssl
  # and libcrypto it brings. `mars --version`, perf stat -r 100 on a loaded machine: 8.3 to
  # 9.6 ms (6.7 to 7.0 ms of CPU) this way, 13.2 to 14.5 ms (11.7 to 12.1 ms of CPU) when
  # mars linked libmosquitto.
  target_link_options(mars PRIVATE -static-libstdc++ -static-libgcc)
elseif(MARS_STATIC_BINARY)
  target_link_options(mars PRIVATE -static)
endif()

# The man page and the bash completion are written by mars itself from its options, so
# they list every option that exists (cli/help_export.cpp).
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/mars.1 ${CMAKE_CURRENT_BINARY_DIR}/mars.bash-completion
  COMMAND mars --export-man > ${CMAKE_CURRENT_BINARY_DIR}/mars.1
  COMMAND mars --export-bash-completion > ${CMAKE_CURRENT_BINARY_DIR}/mars.bash-completion
  DEPENDS mars
  COMMENT "Writing the man page and the bash completion of mars")
add_custom_target(mars_docs ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/mars.1
                                        ${CMAKE_CURRENT_BINARY_DIR}/mars.bash-completion)

include(GNUInstallDirs)
install(TARGETS mars RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mars.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mars.bash-completion
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME mars)
