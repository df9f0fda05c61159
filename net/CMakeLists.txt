# The transports that cross process boundaries: MQTT through libmosquitto. Only built when
# libmosquitto is found (top-level CMakeLists.txt); users see MARS_HAVE_MQTT=1.
mars_library(NAME mars_net DEPS mars_transport)
target_compile_definitions(mars_net PUBLIC MARS_HAVE_MQTT=1)
# Only <mosquitto.h> at build time: libmosquitto itself is dlopen()ed by the first MQTT
# client (net/mosquitto_api.h), so `mars` does not load it, nor the libssl and libcrypto it
# brings, at every start. Do not link PkgConfig::MOSQUITTO here (it would add -lmosquitto).
target_include_directories(mars_net SYSTEM PUBLIC ${MOSQUITTO_INCLUDE_DIRS})
target_compile_options(mars_net PUBLIC ${MOSQUITTO_CFLAGS_OTHER})
target_link_libraries(mars_net PUBLIC ${CMAKE_DL_LIBS})
