# The conformance suite checks a decoder command against the fixtures; here it checks this
# project's own `gencode dump`: raw streams (streams/: geometry and connectivity; attributes/:
# attribute sections) and glTF assets (gltf/).
foreach(suite streams attributes gltf)
  add_test(NAME conformance_${suite}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh "$<TARGET_FILE:gencode> dump" ${CMAKE_CURRENT_SOURCE_DIR}/${suite})
endforeach()

# With -DGENCODE_COVERAGE=ON: every fixture through the instrumented decoder, then a check that
# each decoder line is reached (coverage/README.md).
if(GENCODE_COVERAGE)
  add_test(NAME decoder_coverage
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/coverage/check_decoder_coverage.py
                   --gencode $<TARGET_FILE:gencode> --objects ${PROJECT_BINARY_DIR}/codec/CMakeFiles/gencode_objects.dir)
endif()

# The generators reproduce the committed fixtures byte for byte (generators/README.md): each is
# run into a temporary directory and its output compared; a committed fixture that no generator
# writes must be a frozen one of an earlier format version (format_0_M_*).
add_test(NAME conformance_generators
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/generators/check_generators.py
                 --gencode $<TARGET_FILE:gencode> --attribute-fixture $<TARGET_FILE:gencode_attribute_fixture>)
