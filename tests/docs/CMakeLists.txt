# The documentation (README.md, docs/): links resolve, shown code is the examples' code, the
# quick start is what CI runs, and the words speak to users. Label docs: ctest -L docs.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(check links examples commands words)
  add_test(NAME docs.${check}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.py ${check} ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs.${check} PROPERTIES LABELS docs)
endforeach()
