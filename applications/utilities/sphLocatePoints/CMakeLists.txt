# sphLocatePoints: the cells of an OpenFOAM mesh holding points (mesh reader and locator check)
add_executable(sphLocatePoints sphLocatePoints.C)
target_link_libraries(sphLocatePoints PRIVATE sphFoamMesh)
