# Benchmark peers. Nothing here is part of the normal build or CI: the targets are EXCLUDE_FROM_ALL and
# bench/bench_unwrap.py builds them on demand (cmake --build build --target cgal_parameterize).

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
