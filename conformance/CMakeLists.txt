# The conformance suite checks a decoder command against the fixtures; here it checks this
# project's own `gencode dump`: raw streams (streams/: geometry and connectivity; attributes/:
# attribute sections) and glTF assets (gltf/).
foreach(suite streams attributes gltf)
  add_test(NAME conformance_${suite}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh "$<TARGET_FILE:gencode> dump" ${CMAKE_CURRENT_SOURCE_DIR}/${suite})
endforeach()
