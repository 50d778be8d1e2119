# Installs this build tree with the command the docs give (cmake --install BUILD --prefix P) into a
# scratch prefix, checks that the installed package and apps carry the project's version, then
# configures and builds examples/ against the prefix with find_package(springs), as a user would.
# Arguments: BUILD_DIR, SOURCE_DIR, WORK_DIR, GENERATOR, VERSION, APPS (ON when apps were built).
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
include(${CMAKE_CURRENT_LIST_DIR}/../support/step.cmake)

step(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")

file(GLOB_RECURSE version_files "${prefix}/*/springsConfigVersion.cmake")
if(NOT version_files)
  message(FATAL_ERROR "no springsConfigVersion.cmake under ${prefix}")
endif()
list(GET version_files 0 version_file)
file(STRINGS "${version_file}" version_line REGEX "set\\(PACKAGE_VERSION ")
if(NOT version_line MATCHES "\"${VERSION}\"")
  message(FATAL_ERROR "${version_file} says ${version_line}, the project is ${VERSION}")
endif()
if(APPS)
  step("${prefix}/bin/ex3_micro" --version)
  if(NOT step_output MATCHES " ${VERSION}\n")
    message(FATAL_ERROR "the installed ex3_micro --version says '${step_output}', the project is ${VERSION}")
  endif()
endif()

step(${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples" -B "${WORK_DIR}/build" -G "${GENERATOR}"
     "-DCMAKE_PREFIX_PATH=${prefix}")
step(${CMAKE_COMMAND} --build "${WORK_DIR}/build" --parallel 2)
message("installed springs ${VERSION} into ${prefix} and built examples/ against it")
