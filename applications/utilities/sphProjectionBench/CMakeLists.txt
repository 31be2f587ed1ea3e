# sphProjectionBench: the speed of meshProjection's projection (prints figures; not a test)
add_executable(sphProjectionBench sphProjectionBench.C)
target_link_libraries(sphProjectionBench PRIVATE sphModels)
