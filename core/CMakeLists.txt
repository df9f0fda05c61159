mars_library(NAME mars_core DEPS nlohmann_json::nlohmann_json)
# fmt in its library mode, compiled once in fmt_library.cpp: not fmt::fmt-header-only (which
# compiles fmt again in every file) and not fmt::fmt (a shared library; the mars binary is
# static and Debian ships no libfmt.a). Only fmt's headers are taken from its package.
target_include_directories(mars_core SYSTEM PUBLIC
                           $<TARGET_PROPERTY:fmt::fmt,INTERFACE_INCLUDE_DIRECTORIES>)
