find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# What every app links: the library, CLI11, toml++ and nlohmann-json (the summaries; the library
# itself stays Eigen-only). apps/common is header-only app support.
add_library(springs_app_support INTERFACE)
target_include_directories(springs_app_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(springs_app_support INTERFACE springs::springs CLI11::CLI11 tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json)
target_compile_definitions(springs_app_support INTERFACE SPRINGS_APP_VERSION="${PROJECT_VERSION}")
if(SPRINGS_HAVE_RENDER)
  target_link_libraries(springs_app_support INTERFACE springs::render)
endif()

foreach(app ex1_random ex2_spring ex3_micro ex4_macro bonus1_slide3d bonus2_marble)
  add_executable(${app} ${app}.cpp)
  target_link_libraries(${app} PRIVATE springs_app_support)
  target_compile_options(${app} PRIVATE -Wall -Wextra)
  install(TARGETS ${app} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()

# The ex3 and bonus1 sweeps run its surfaces on std::thread workers.
find_package(Threads REQUIRED)
target_link_libraries(ex3_micro PRIVATE Threads::Threads)
target_link_libraries(bonus1_slide3d PRIVATE Threads::Threads)

# Bonus exercise 3: the event-driven hard-sphere gas.
add_executable(bonus3_gas bonus3_gas.cpp)
target_link_libraries(bonus3_gas PRIVATE springs_app_support)
target_compile_options(bonus3_gas PRIVATE -Wall -Wextra)
install(TARGETS bonus3_gas RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
