set(GENCODE_SOURCES
  src/range_coder.cpp
  src/quantization.cpp
  src/kdtree_coder.cpp
  src/stream_format.cpp
  src/crc32c.cpp
  src/message.cpp
  src/connectivity/candidate_query.cpp
  src/connectivity/coder.cpp
  src/connectivity/header.cpp
  src/connectivity/incidence.cpp
  src/exact/wide_int.cpp
  src/exact/exact_geometry.cpp
  src/mixed/surface_front.cpp
  src/mixed/surface_points.cpp
  src/mixed/vertex_copies.cpp
  src/mixed/mixed_coder.cpp
  src/attribute_traversal.cpp
  src/attribute_coder.cpp
  src/weld.cpp
  src/pipeline.cpp)

add_library(gencode_objects OBJECT ${GENCODE_SOURCES})
if(GENCODE_COVERAGE)
  target_compile_options(gencode_objects PRIVATE --coverage -O0)
endif()
target_include_directories(gencode_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)

add_library(gencode_static STATIC $<TARGET_OBJECTS:gencode_objects>)
set_target_properties(gencode_static PROPERTIES OUTPUT_NAME gencode)
target_include_directories(gencode_static PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(gencode_static PROPERTIES EXPORT_NAME gencode)
add_library(gencode::gencode ALIAS gencode_static)
# cmake --install: the static library and its one header (the top-level CMakeLists.txt writes
# the package that names them).
install(TARGETS gencode_static EXPORT gencodeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES include/gencode.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
add_library(gencode_shared SHARED $<TARGET_OBJECTS:gencode_objects>)
set_target_properties(gencode_shared PROPERTIES OUTPUT_NAME gencode)
target_include_directories(gencode_shared PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)

if(GENCODE_TESTS)
  add_executable(codec_tests
    test/range_coder_test.cpp
    test/quantization_test.cpp
    test/kdtree_coder_test.cpp
    test/stream_format_test.cpp
    test/checksum_test.cpp
    test/candidate_query_test.cpp
    test/connectivity_coder_test.cpp
    test/exact_geometry_test.cpp
    test/circumsphere_prior_test.cpp
    test/attribute_coder_test.cpp
    test/mixed_coder_test.cpp
    test/weld_test.cpp)
  target_include_directories(codec_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(codec_tests PRIVATE gencode_static GTest::gtest_main)
  gtest_discover_tests(codec_tests DISCOVERY_TIMEOUT 60)
endif()

if(GENCODE_FUZZ)
  add_executable(fuzz_decode fuzz/fuzz_decode.cpp)
  target_link_options(fuzz_decode PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_decode PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  target_link_libraries(fuzz_decode PRIVATE gencode_static)
endif()

# The attribute conformance fixtures (conformance/streams: attributes_*, attribute_*); the writer
# lives with the other fixture generators in conformance/generators/.
add_executable(gencode_attribute_fixture ${PROJECT_SOURCE_DIR}/conformance/generators/attribute_fixture.cpp)
target_link_libraries(gencode_attribute_fixture PRIVATE gencode_static)
