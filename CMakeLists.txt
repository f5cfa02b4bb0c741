cmake_minimum_required(VERSION 3.20)
project(gencode VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(GENCODE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GENCODE_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(GENCODE_TOOLS "Build gltf_tool (needs tinygltf, Draco)" ON)
option(GENCODE_TESTS "Build the tests (needs GoogleTest)" ON)
# The decoder coverage check (conformance/coverage/): the codec library instrumented for gcov
# (-O0, so that lines map one to one), and the ctest decoder_coverage that runs the conformance
# fixtures through it and fails on a decoder line no fixture reaches.
option(GENCODE_COVERAGE "Instrument the codec library for gcov and add the decoder_coverage test" OFF)

# Bit-exactness: no fused multiply-add contraction, no fast-math, anywhere.
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers -ffp-contract=off -fno-fast-math)
set(CMAKE_CXX_FLAGS_RELEASE "-O2")
if(GENCODE_FUZZ)
  # Coverage instrumentation for the library; the fuzz targets add the libFuzzer driver.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -g -O1)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GENCODE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -O1 -g)
  add_link_options(-fsanitize=address,undefined)
endif()

if(GENCODE_COVERAGE)
  add_link_options(--coverage)
endif()

if(GENCODE_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# Where the shared corpus lives, when it is there (tests that use it skip nothing else).
set(GENCODE_CORPUS_DIR "${CMAKE_SOURCE_DIR}/../shared/corpus" CACHE PATH "The shared mesh corpus")
set(GENCODE_TESTDATA_DIR "${CMAKE_SOURCE_DIR}/testdata")

include(GNUInstallDirs)
add_subdirectory(codec)
# The fuzz build (GENCODE_TOOLS=OFF) still takes gltf_tool/ for its fuzz targets, which need
# neither Draco nor the CLI.
if(GENCODE_TOOLS OR GENCODE_FUZZ)
  add_subdirectory(gltf_tool)
endif()
if(GENCODE_TESTS AND GENCODE_TOOLS)
  add_subdirectory(conformance)
endif()

# The CMake package and the pkg-config files for `cmake --install` (cmake/README.md).
include(CMakePackageConfigHelpers)
set(GENCODE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/gencode)
install(EXPORT gencodeTargets NAMESPACE gencode:: DESTINATION ${GENCODE_CMAKE_DIR})
if(GENCODE_TOOLS)
  install(EXPORT gencodeGltfTargets NAMESPACE gencode:: DESTINATION ${GENCODE_CMAKE_DIR})
endif()
configure_package_config_file(cmake/gencodeConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/gencodeConfig.cmake
                              INSTALL_DESTINATION ${GENCODE_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/gencodeConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gencodeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/gencodeConfigVersion.cmake
        DESTINATION ${GENCODE_CMAKE_DIR})
# The .pc files find the prefix from where they lie (pkg-config's pcfiledir), so that the tree
# can be installed anywhere (cmake --install --prefix P) and moved.
file(RELATIVE_PATH GENCODE_PC_TO_PREFIX /p/${CMAKE_INSTALL_LIBDIR}/pkgconfig /p)
set(GENCODE_PC_FILES gencode.pc)
if(GENCODE_TOOLS)
  list(APPEND GENCODE_PC_FILES gencode-gltf.pc)
endif()
foreach(pc ${GENCODE_PC_FILES})
  configure_file(cmake/${pc}.in ${CMAKE_CURRENT_BINARY_DIR}/${pc} @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${pc} DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()
