add_executable(gltf_tool_tests mesh_io_test.cpp draco_baseline_test.cpp corpus_roundtrip_test.cpp
  tinygltf_test.cpp gltf_transcoder_test.cpp attribute_corpus_test.cpp)
target_link_libraries(gltf_tool_tests PRIVATE gencode_gltf gencode_io gencode_draco_baseline gencode_tinygltf
                      gencode_static GTest::gtest_main)
target_compile_definitions(gltf_tool_tests PRIVATE
  GENCODE_TESTDATA_DIR="${GENCODE_TESTDATA_DIR}" GENCODE_CORPUS_DIR="${GENCODE_CORPUS_DIR}")
gtest_discover_tests(gltf_tool_tests DISCOVERY_TIMEOUT 60)
# The bench as a smoke test: both coders' round trips are checked (its exit status); no timing
# is asserted (times are for the bench's reader, not for tests).
add_test(NAME bench_smoke COMMAND gencode_bench --repeats 1 ${GENCODE_TESTDATA_DIR}/samples)
# glTF-Validator (npm, installed into .tools/ by scripts/install_deps.sh) on the transcoder's
# outputs: the shipped assets (and those in other encodings), and the corpus when it is there.
add_test(NAME gltf_validator COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gltf_validator_test.sh $<TARGET_FILE:gencode>
         ${CMAKE_SOURCE_DIR}/.tools ${GENCODE_TESTDATA_DIR}/gltf ${GENCODE_TESTDATA_DIR}/gltf_encodings
         ${GENCODE_CORPUS_DIR}/gltf)
add_test(NAME gencode_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:gencode> ${GENCODE_TESTDATA_DIR})
# cmake --install into a temporary prefix, and a consumer project built against it (consumer/).
# A sanitizer build installs instrumented libraries: the consumer is built with the same flags.
set(GENCODE_CONSUMER_FLAGS "")
if(GENCODE_SANITIZE)
  set(GENCODE_CONSUMER_FLAGS "-fsanitize=address,undefined")
endif()
add_test(NAME install_consumer COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer_test.sh ${CMAKE_BINARY_DIR}
         ${CMAKE_SOURCE_DIR} "${GENCODE_CONSUMER_FLAGS}")
