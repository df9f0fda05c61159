# The reactive side is the paper's boxes, one library ("room") each. A room links only the
# rooms below it, in this order from the bottom (scripts/check_layers.py checks the include
# lines against it; README.md says what each room holds):
#   transport -> agents -> failures -> tprime -> observation -> repair -> team -> execution
#   -> control
# transport (the protocol's words, the messages, the in-process bus) needs only core, so
# that every room speaks the protocol's words; net/ (MQTT) builds on transport alone; cli/
# on control.
add_subdirectory(transport)
add_subdirectory(agents)
add_subdirectory(failures)
add_subdirectory(tprime)
add_subdirectory(observation)
add_subdirectory(repair)
add_subdirectory(team)
add_subdirectory(execution)
add_subdirectory(control)
