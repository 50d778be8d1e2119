# Installs springs into a scratch prefix, then configures, builds and runs tests/consumer
# against it: proof that find_package(springs CONFIG REQUIRED) works for other projects.
file(REMOVE_RECURSE "${WORK_DIR}")
include(${CMAKE_CURRENT_LIST_DIR}/../support/step.cmake)
step(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/springs-build -G ${GENERATOR}
     -DSPRINGS_BUILD_APPS=OFF -DSPRINGS_BUILD_TESTS=OFF -DSPRINGS_BUILD_BENCHMARKS=OFF -DSPRINGS_RENDER=OFF
     -DCMAKE_INSTALL_PREFIX=${WORK_DIR}/prefix)
step(${CMAKE_COMMAND} --install ${WORK_DIR}/springs-build)
step(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${WORK_DIR}/consumer-build -G ${GENERATOR}
     -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix)
step(${CMAKE_COMMAND} --build ${WORK_DIR}/consumer-build)
step(${WORK_DIR}/consumer-build/consumer)
