# One main() per process; what they share (options, signals, the filter loop) is eeball::process.
add_library(eeball_process STATIC ProcessMain.cpp FilterProcess.cpp)
target_link_libraries(eeball_process PUBLIC eeball_framework eeball_messages lcm PRIVATE eeball_commandline)
eeball_export(eeball_process process)

eeball_binary(perception SOURCES perception.cpp LINKS eeball_infrastructure eeball_perception eeball_process)
eeball_binary(localization SOURCES localization.cpp LINKS eeball_infrastructure eeball_modeling eeball_process)
eeball_binary(behaviour SOURCES behaviour.cpp LINKS eeball_infrastructure eeball_behaviour eeball_process)
