# Header-only: rotations and kinematics are templates (double and ceres::Jet).
add_library(flightid_frames INTERFACE)
add_library(flightid::frames ALIAS flightid_frames)
set_target_properties(flightid_frames PROPERTIES EXPORT_NAME frames)
target_include_directories(flightid_frames INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(flightid_frames INTERFACE flightid::core)
install(TARGETS flightid_frames EXPORT flightidTargets)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flightid/frames
        FILES_MATCHING PATTERN "*.h")
