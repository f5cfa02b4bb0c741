# The WebAssembly decoder: the codec's own sources (codec/CMakeLists.txt's GENCODE_SOURCES, read
# from that file at configure time, so that files moving inside codec/ need no change here)
# plus the C ABI wrapper src/cpp/gencode_wasm.cpp, linked by Emscripten into one standalone .wasm
# that src/gencode.js instantiates itself (no Emscripten JS glue). Built by build.sh:
#   emcmake cmake -S web -B build-wasm && cmake --build build-wasm
cmake_minimum_required(VERSION 3.20)
project(gencode_web LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(GENCODE_WASM_OPT "-O2" CACHE STRING "Optimisation level of the wasm build (-O2, -O3, -Os, -Oz)")
option(GENCODE_WASM_SIMD "Compile with -msimd128" OFF)

# As the native build (../CMakeLists.txt): bit-exact float arithmetic, no contraction.
add_compile_options(-ffp-contract=off -fno-fast-math -fno-exceptions -fno-rtti)
if(GENCODE_WASM_SIMD)
  add_compile_options(-msimd128)
endif()
# Bulk memory (every browser since 2021, node 14+): memset and memcpy become memory.fill and
# memory.copy, which the engine runs natively. The decoder clears its context models (64 KB in
# the mixed method) per stream: without it memset was a quarter of the time of a small stream
# in node (web/README.md, "Speed").
option(GENCODE_WASM_BULK_MEMORY "Compile and link with -mbulk-memory" ON)
if(GENCODE_WASM_BULK_MEMORY)
  add_compile_options(-mbulk-memory)
  add_link_options(-mbulk-memory)
endif()
# Saturating float-to-integer conversions (every browser since 2021, node 12+): without them
# each conversion of a double to an integer is a range check and a branch around the trapping
# instruction (the dequantisation, the octahedral maps, the attribute stores, the limits).
option(GENCODE_WASM_NONTRAPPING_FPTOINT "Compile and link with -mnontrapping-fptoint" ON)
if(GENCODE_WASM_NONTRAPPING_FPTOINT)
  add_compile_options(-mnontrapping-fptoint)
  add_link_options(-mnontrapping-fptoint)
endif()
# The range coder's models all zero bytes when new (codec/src/range_coder.h): their tables are
# cleared by memory.fill, not by a loop of stores (most of a small stream's decode in V8).
add_compile_definitions(GENCODE_ZEROED_MODELS)
set(CMAKE_CXX_FLAGS_RELEASE "")
set(CMAKE_C_FLAGS_RELEASE "")

# The codec's source list, read from codec/CMakeLists.txt (its GENCODE_SOURCES), so that the wasm
# build always compiles exactly the files the native library does. (add_subdirectory(codec) is
# not used: that file also names tools and tests by paths relative to the repository's root.)
set(codec_dir ${CMAKE_CURRENT_SOURCE_DIR}/../codec)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${codec_dir}/CMakeLists.txt)
file(READ ${codec_dir}/CMakeLists.txt codec_cmake)
string(REGEX MATCH "set\\(GENCODE_SOURCES([^)]*)\\)" _ "${codec_cmake}")
string(REGEX REPLACE "[ \t\r\n]+" ";" codec_sources "${CMAKE_MATCH_1}")
list(FILTER codec_sources EXCLUDE REGEX "^$")
list(TRANSFORM codec_sources PREPEND ${codec_dir}/)
list(LENGTH codec_sources n)
if(n EQUAL 0)
  message(FATAL_ERROR "no GENCODE_SOURCES found in ${codec_dir}/CMakeLists.txt")
endif()
message(STATUS "codec sources: ${n} files from codec/CMakeLists.txt")
# Include paths: codec/include, codec/src and its sub-folders (the codec's private headers).
file(GLOB_RECURSE codec_headers LIST_DIRECTORIES false ${codec_dir}/src/*.h)
set(codec_includes ${codec_dir}/include ${codec_dir}/src)
foreach(h ${codec_headers})
  get_filename_component(d ${h} DIRECTORY)
  list(APPEND codec_includes ${d})
endforeach()
list(REMOVE_DUPLICATES codec_includes)

set(exports _gc_limits _gc_input _gc_error _gc_table _gc_outputs _gc_version _gc_is_core _gc_decode)
string(REPLACE ";" "," exports "${exports}")
set(link_options --no-entry -sSTANDALONE_WASM=1 -sEXPORTED_FUNCTIONS=${exports} -sALLOW_MEMORY_GROWTH=1
  -sMAXIMUM_MEMORY=4GB -sINITIAL_MEMORY=1MB -sTOTAL_STACK=256KB -sMALLOC=none -sFILESYSTEM=0
  -sERROR_ON_UNDEFINED_SYMBOLS=1)

# The full module: every stream.
add_executable(gencode_decoder src/cpp/gencode_wasm.cpp src/cpp/arena.cpp ${codec_sources})
target_include_directories(gencode_decoder PRIVATE ${codec_includes})
target_compile_options(gencode_decoder PRIVATE ${GENCODE_WASM_OPT})
set_target_properties(gencode_decoder PROPERTIES SUFFIX ".wasm")
target_link_options(gencode_decoder PRIVATE ${GENCODE_WASM_OPT} ${link_options})

# The core module (gencode_core.wasm): the same sources less the classic method's connectivity
# decoder (connectivity/coder.cpp and the candidate search and exact predicates only it uses),
# whose entry points src/cpp/core_stubs.cpp replaces by a refusal, and less the
# mixed section's surface points (mixed/surface_points.cpp, format 0.9: about 900 bytes brotli
# for the rare streams with vertices in no triangle; src/cpp/core_stubs.cpp too). It
# decodes every stream without a connectivity section or surface points: the mixed method (what
# gencode compress writes for triangles), point sets, every attribute; src/gencode.js hands the
# others (lines, triangles the classic method coded, scans with unused vertices on the surface)
# to the full module, loaded when first needed. Its flags are the ones
# that measured smallest without losing speed (web/README.md: -Os/-Oz decode 3 to 4 times
# slower: libc++'s accessors stay calls): -O2's passes with a lower inlining threshold and no
# unrolling or vectorising, and binaryen's -Oz at the link.
set(classic_only connectivity/coder.cpp connectivity/candidate_query.cpp connectivity/incidence.cpp
  exact/exact_geometry.cpp exact/wide_int.cpp mixed/surface_points.cpp)
list(TRANSFORM classic_only PREPEND ${codec_dir}/src/)
set(core_sources ${codec_sources})
list(REMOVE_ITEM core_sources ${classic_only})
set(GENCODE_WASM_CORE_OPT "-O2;-fno-unroll-loops;-fno-vectorize;SHELL:-mllvm -inline-threshold=75"
  CACHE STRING "Compile options of the core module")
# The wrapper and the connectivity header (each run once per stream) with almost no inlining:
# 200 bytes less.
set(core_cold src/cpp/gencode_wasm.cpp src/cpp/arena.cpp ${codec_dir}/src/connectivity/header.cpp)
list(REMOVE_ITEM core_sources ${codec_dir}/src/connectivity/header.cpp)
add_library(gencode_core_cold OBJECT ${core_cold})
target_include_directories(gencode_core_cold PRIVATE ${codec_includes})
target_compile_options(gencode_core_cold PRIVATE -O2 -fno-unroll-loops -fno-vectorize "SHELL:-mllvm -inline-threshold=5")
# The two files whose loops the mixed method's decode spends its time in (the front pass, the
# attribute loop) with -O2's loop unrolling: 6 to 10% faster in node for about 650 bytes brotli;
# unrolling everywhere was no faster and 550 bytes more, -O2 for the mixed coder 1,400 more.
set(core_unrolled mixed/mixed_coder.cpp attribute_coder.cpp)
list(TRANSFORM core_unrolled PREPEND ${codec_dir}/src/)
list(REMOVE_ITEM core_sources ${core_unrolled})
add_library(gencode_core_unrolled OBJECT ${core_unrolled})
target_include_directories(gencode_core_unrolled PRIVATE ${codec_includes})
set(core_unrolled_opt ${GENCODE_WASM_CORE_OPT})
list(REMOVE_ITEM core_unrolled_opt -fno-unroll-loops)
target_compile_options(gencode_core_unrolled PRIVATE ${core_unrolled_opt})
add_executable(gencode_core src/cpp/core_stubs.cpp ${core_sources} $<TARGET_OBJECTS:gencode_core_cold>
  $<TARGET_OBJECTS:gencode_core_unrolled>)
target_include_directories(gencode_core PRIVATE ${codec_includes})
target_compile_options(gencode_core PRIVATE ${GENCODE_WASM_CORE_OPT})
# Size-first choices in the codec's sources (codec/src/range_coder.h): the same decoding.
target_compile_definitions(gencode_core PRIVATE GENCODE_SMALL_DECODER)
target_compile_definitions(gencode_core_cold PRIVATE GENCODE_SMALL_DECODER)
target_compile_definitions(gencode_core_unrolled PRIVATE GENCODE_SMALL_DECODER)
set_target_properties(gencode_core PROPERTIES SUFFIX ".wasm")
# binaryen's -Oz run until it converges: 140 bytes less.
target_link_options(gencode_core PRIVATE -Oz -sBINARYEN_EXTRA_PASSES=--converge ${link_options})

