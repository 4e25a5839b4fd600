file(GLOB FSI_coupler_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_executable(fsi-coupler ${FSI_coupler_SOURCES})
target_link_libraries(fsi-coupler PRIVATE fsicommon)
