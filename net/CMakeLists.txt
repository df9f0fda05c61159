# The transports that cross process boundaries: MQTT through libmosquitto. Only built when
# libmosquitto is found (top-level CMakeLists.txt); users see MARS_HAVE_MQTT=1.
mars_library(NAME mars_net DEPS mars_reactive PkgConfig::MOSQUITTO)
target_compile_definitions(mars_net PUBLIC MARS_HAVE_MQTT=1)
