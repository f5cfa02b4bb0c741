# The conformance suite checks a decoder command against the fixtures in streams/; here it
# checks this project's own `gencode dump`.
add_test(NAME conformance
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh "$<TARGET_FILE:gencode> dump" ${CMAKE_CURRENT_SOURCE_DIR}/streams)
