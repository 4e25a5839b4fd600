# The spine: protocol, coupler and launcher proven with toy components (closed-form answers).
add_executable(toy-fluid toy.c)
target_compile_definitions(toy-fluid PRIVATE TOY_ROLE_FLUID)
target_link_libraries(toy-fluid PRIVATE fsicommon)
add_executable(toy-solid toy.c)
target_link_libraries(toy-solid PRIVATE fsicommon)
