# libFuzzer targets (clang only): configure with -DGENUSMAP_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++.
add_executable(fuzz_build_mesh fuzz_build_mesh.cpp)
target_link_libraries(fuzz_build_mesh PRIVATE genusmap_native)
target_include_directories(fuzz_build_mesh PRIVATE "${CMAKE_SOURCE_DIR}/native/src")
target_compile_options(fuzz_build_mesh PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_build_mesh PRIVATE -fsanitize=fuzzer,address,undefined)

add_executable(fuzz_read_polygons fuzz_read_polygons.cpp)
target_link_libraries(fuzz_read_polygons PRIVATE genusmap_native)
target_compile_options(fuzz_read_polygons PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_read_polygons PRIVATE -fsanitize=fuzzer,address,undefined)
