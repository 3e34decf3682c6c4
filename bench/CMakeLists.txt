# Benchmark peers and the floor. Nothing here is part of the normal build or CI: the targets are EXCLUDE_FROM_ALL and
# the bench/ scripts build them on demand (cmake --build build --target cgal_parameterize laplacian_solve).

# The floor of bench_cut.py and bench_unwrap.py: one Cholesky solve of a mesh's cotangent Laplacian.
add_executable(laplacian_solve EXCLUDE_FROM_ALL laplacian_solve.cpp)
target_link_libraries(laplacian_solve PRIVATE genusmap_native)
set_target_properties(laplacian_solve PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")

find_package(CGAL QUIET)
if(CGAL_FOUND)
  include(CGAL_Eigen3_support)
endif()
if(TARGET CGAL::Eigen3_support)
  add_executable(cgal_parameterize EXCLUDE_FROM_ALL cgal_parameterize.cpp)
  target_link_libraries(cgal_parameterize PRIVATE CGAL::CGAL CGAL::Eigen3_support)
  set_target_properties(cgal_parameterize PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
else()
  message(STATUS "genusmap: CGAL with Eigen not found, the CGAL parameterization peer of the unwrap benchmark is off")
endif()
