# OpenImageIO for `gatun render`: defines the target gatun_openimageio (INTERFACE) and sets
# GATUN_HAVE_OPENIMAGEIO when the library and its headers are there.
#
# Debian 12's OpenImageIOConfig.cmake has two problems:
# - its targets file checks for every tool executable (oiiotool, iv, ...), which only the
#   openimageio-tools package installs (with Qt), and stops the configure with FATAL_ERROR, even
#   under QUIET, when they are missing;
# - OpenImageIO::OpenImageIO lists a non-existent /usr/include/opencv4 (generation fails) and
#   /usr/include itself (as a system directory it breaks libstdc++'s #include_next).
# So the config package is used only when its tools are installed, with the include
# directories filtered to existing, non-implicit ones; otherwise the library is found directly.
set(GATUN_HAVE_OPENIMAGEIO OFF)
add_library(gatun_openimageio INTERFACE)
find_program(GATUN_OIIOTOOL oiiotool)
if(GATUN_OIIOTOOL)
  find_package(OpenImageIO CONFIG QUIET)
endif()
if(TARGET OpenImageIO::OpenImageIO)
  foreach(_oiio_target OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
    if(TARGET ${_oiio_target})
      get_target_property(_oiio_dirs ${_oiio_target} INTERFACE_INCLUDE_DIRECTORIES)
      set(_oiio_kept)
      foreach(_dir IN LISTS _oiio_dirs)
        if(EXISTS "${_dir}" AND NOT _dir IN_LIST CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES
            AND NOT _dir STREQUAL "/usr/include")
          list(APPEND _oiio_kept "${_dir}")
        endif()
      endforeach()
      set_target_properties(${_oiio_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_kept}")
    endif()
  endforeach()
  target_link_libraries(gatun_openimageio INTERFACE OpenImageIO::OpenImageIO)
  set(GATUN_HAVE_OPENIMAGEIO ON)
  message(STATUS "gatun render: OpenImageIO ${OpenImageIO_VERSION} (config package)")
else()
  find_path(GATUN_OIIO_INCLUDE_DIR OpenImageIO/imageio.h)
  find_library(GATUN_OIIO_LIBRARY OpenImageIO)
  find_library(GATUN_OIIO_UTIL_LIBRARY OpenImageIO_Util)
  if(GATUN_OIIO_INCLUDE_DIR AND GATUN_OIIO_LIBRARY AND GATUN_OIIO_UTIL_LIBRARY)
    if(NOT GATUN_OIIO_INCLUDE_DIR STREQUAL "/usr/include")
      target_include_directories(gatun_openimageio INTERFACE "${GATUN_OIIO_INCLUDE_DIR}")
    endif()
    target_link_libraries(gatun_openimageio INTERFACE
      "${GATUN_OIIO_LIBRARY}" "${GATUN_OIIO_UTIL_LIBRARY}")
    set(GATUN_HAVE_OPENIMAGEIO ON)
    message(STATUS "gatun render: OpenImageIO ${GATUN_OIIO_LIBRARY} (config package unusable "
      "without openimageio-tools; found directly)")
  else()
    message(STATUS "gatun render: OpenImageIO not found (libopenimageio-dev): "
      "`gatun render` will not write images")
  endif()
endif()
if(GATUN_HAVE_OPENIMAGEIO)
  target_compile_definitions(gatun_openimageio INTERFACE GATUN_HAVE_OPENIMAGEIO)
endif()
