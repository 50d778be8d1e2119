# Optional offscreen rendering: OSMesa (software OpenGL through llvmpipe), libdeflate (PNG
# compression), libpng (PNG reading) and a thread library for the background PNG encoder.  Included from the top-level CMakeLists.txt right after
# springs::springs is defined, so plain set() reaches the parent scope.
#
#   SPRINGS_RENDER=AUTO  render when OSMesa, libdeflate, libpng and threads are all found (the default)
#   SPRINGS_RENDER=ON    the same, but a missing dependency is a configuration error
#   SPRINGS_RENDER=OFF   no rendering; springs::render is not defined
#
# Sets SPRINGS_HAVE_RENDER to ON or OFF.  When ON, the INTERFACE target springs::render carries the
# include paths, the libraries and the compile definition SPRINGS_HAVE_RENDER=1.  Nothing is
# downloaded: on Debian the dependencies are libosmesa6-dev, libdeflate-dev and libpng-dev.

set(SPRINGS_HAVE_RENDER OFF)
string(TOUPPER "${SPRINGS_RENDER}" springs_render_mode)

if(NOT springs_render_mode MATCHES "^(AUTO|ON|OFF)$")
  message(FATAL_ERROR "SPRINGS_RENDER must be AUTO, ON or OFF, got '${SPRINGS_RENDER}'")
endif()

if(springs_render_mode STREQUAL "OFF")
  message(STATUS "springs: rendering OFF (SPRINGS_RENDER=OFF)")
  return()
endif()

set(springs_render_missing "")

find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(SPRINGS_OSMESA QUIET IMPORTED_TARGET osmesa)
  pkg_check_modules(SPRINGS_DEFLATE QUIET IMPORTED_TARGET libdeflate)
endif()
if(NOT SPRINGS_OSMESA_FOUND)
  list(APPEND springs_render_missing "OSMesa (pkg-config module 'osmesa', Debian package libosmesa6-dev)")
endif()
if(NOT SPRINGS_DEFLATE_FOUND)
  list(APPEND springs_render_missing "libdeflate (pkg-config module 'libdeflate', Debian package libdeflate-dev)")
endif()

find_package(PNG QUIET)
if(NOT PNG_FOUND)
  list(APPEND springs_render_missing "libpng (Debian package libpng-dev)")
endif()

set(THREADS_PREFER_PTHREAD_FLAG ON)
find_package(Threads QUIET)
if(NOT Threads_FOUND)
  list(APPEND springs_render_missing "a thread library (Threads)")
endif()

if(springs_render_missing)
  list(JOIN springs_render_missing ", " springs_render_missing_text)
  if(springs_render_mode STREQUAL "ON")
    message(FATAL_ERROR "springs: SPRINGS_RENDER=ON but rendering needs ${springs_render_missing_text}. "
                        "Install them (tools/install-deps.sh) or configure with -DSPRINGS_RENDER=AUTO or OFF.")
  endif()
  message(STATUS "springs: rendering OFF (missing ${springs_render_missing_text})")
  return()
endif()

add_library(springs_render INTERFACE)
add_library(springs::render ALIAS springs_render)
target_link_libraries(springs_render INTERFACE springs::springs PkgConfig::SPRINGS_OSMESA PkgConfig::SPRINGS_DEFLATE PNG::PNG Threads::Threads)
target_compile_definitions(springs_render INTERFACE SPRINGS_HAVE_RENDER=1)

set(SPRINGS_HAVE_RENDER ON)
message(STATUS "springs: rendering ON (OSMesa ${SPRINGS_OSMESA_VERSION}, libdeflate ${SPRINGS_DEFLATE_VERSION}, libpng ${PNG_VERSION_STRING})")
