# The plain structs modules exchange through the blackboard (header-only).
add_library(eeball_representations INTERFACE)
target_link_libraries(eeball_representations INTERFACE Eigen3::Eigen opencv_core)
eeball_export(eeball_representations representations)

# BallSpecification.h from config/ball.toml (the ball's one home; the simulator reads the same file)
set(_eeball_ball_toml ${PROJECT_SOURCE_DIR}/config/ball.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_eeball_ball_toml})
file(STRINGS ${_eeball_ball_toml} _eeball_ball_line REGEX "^radius[ \t]*=")
if(NOT _eeball_ball_line MATCHES "^radius[ \t]*=[ \t]*([0-9]*\\.?[0-9]+)")
  message(FATAL_ERROR "${_eeball_ball_toml}: no 'radius = <metres>' line")
endif()
set(EEBALL_BALL_RADIUS ${CMAKE_MATCH_1})
set(_eeball_generated ${PROJECT_BINARY_DIR}/generated)
configure_file(BallSpecification.h.in ${_eeball_generated}/eeball/representations/BallSpecification.h @ONLY)
target_include_directories(eeball_representations INTERFACE $<BUILD_INTERFACE:${_eeball_generated}>)
install(FILES ${_eeball_generated}/eeball/representations/BallSpecification.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/eeball/representations)
