# fsi-meshmotion: main.c is the executable; every other .c file here is the physics, in libfsimeshmotion so that
# tests can call it directly.
file(GLOB FSI_meshmotion_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
list(REMOVE_ITEM FSI_meshmotion_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.c)
if(FSI_meshmotion_SOURCES)
  add_library(fsimeshmotion STATIC ${FSI_meshmotion_SOURCES})
  target_include_directories(fsimeshmotion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  # LAPACK (dsyev, the plane of a slip group) is PETSc's dependency, but its pkg-config file names
  # only libpetsc
  find_package(LAPACK REQUIRED)
  target_link_libraries(fsimeshmotion PUBLIC fsicommon ${LAPACK_LIBRARIES})
else()
  add_library(fsimeshmotion INTERFACE)
  target_include_directories(fsimeshmotion INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fsimeshmotion INTERFACE fsicommon)
endif()
add_executable(fsi-meshmotion main.c)
target_link_libraries(fsi-meshmotion PRIVATE fsimeshmotion)
