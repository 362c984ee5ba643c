# Finds OpenFOAM v1912: its libraries (Debian's libopenfoam, or $FOAM_LIBBIN of
# a sourced OpenFOAM environment), its project folder (etc/controlDict, what
# OpenFOAM reads at run time: $WM_PROJECT_DIR) and its headers (src/*/lnInclude:
# a source tree at $WM_PROJECT_DIR, or the one scripts/install-deps unpacks from
# Debian's source package into its prefix, since Debian ships no OpenFOAM headers).
# No path is written here: every location comes from the environment, the
# install script or CMake's own search prefixes, and each can be set by hand
# with -DOpenFOAM_SOURCE_DIR=... / -DOpenFOAM_PROJECT_DIR=... / -DOpenFOAM_CORE_LIBRARY=...
#
# Defines OpenFOAM_FOUND, OpenFOAM_VERSION, OpenFOAM_LIBRARY_DIR, OpenFOAM_SOURCE_DIR,
# OpenFOAM_PROJECT_DIR, OpenFOAM_MISSING (what is absent), and the function
# openfoam_add_application(target SOURCES ... LIBS ... INCLUDES ...).

# Where scripts/install-deps puts the headers: $PFC_DEPS, or the script's default.
if(NOT PFC_DEPS)
  if(DEFINED ENV{PFC_DEPS})
    set(pfc_deps_default "$ENV{PFC_DEPS}")
  else()
    execute_process(COMMAND "${CMAKE_CURRENT_LIST_DIR}/../scripts/install-deps" --prefix
                    OUTPUT_VARIABLE pfc_deps_default OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      set(pfc_deps_default "")
    endif()
  endif()
  set(PFC_DEPS "${pfc_deps_default}" CACHE PATH "Install prefix of scripts/install-deps (the OpenFOAM headers)")
endif()

# Headers: a full source tree named by WM_PROJECT_DIR wins over the unpacked one.
find_path(OpenFOAM_SOURCE_DIR
  NAMES src/finiteVolume/lnInclude/fvCFD.H
  HINTS ENV WM_PROJECT_DIR "${PFC_DEPS}/openfoam-1912"
  NO_DEFAULT_PATH
  DOC "OpenFOAM v1912 source tree with src/*/lnInclude (headers)")

# Run-time project folder: $WM_PROJECT_DIR, or <prefix>/share/openfoam (Debian).
set(pfc_share_openfoam "")
foreach(prefix ${CMAKE_SYSTEM_PREFIX_PATH})
  list(APPEND pfc_share_openfoam "${prefix}/share/openfoam")
endforeach()
find_path(OpenFOAM_PROJECT_DIR
  NAMES etc/controlDict
  HINTS ENV WM_PROJECT_DIR
  PATHS ${pfc_share_openfoam}
  NO_DEFAULT_PATH
  DOC "OpenFOAM's project folder (etc/controlDict), what WM_PROJECT_DIR names at run time")

# Libraries: a sourced environment's FOAM_LIBBIN, else CMake's library search (Debian: /usr/lib).
find_library(OpenFOAM_CORE_LIBRARY NAMES OpenFOAM HINTS ENV FOAM_LIBBIN)

set(OpenFOAM_MISSING "")
if(NOT OpenFOAM_CORE_LIBRARY)
  list(APPEND OpenFOAM_MISSING "libOpenFOAM.so (Debian: libopenfoam)")
else()
  get_filename_component(OpenFOAM_LIBRARY_DIR "${OpenFOAM_CORE_LIBRARY}" DIRECTORY)
endif()
if(NOT OpenFOAM_SOURCE_DIR)
  list(APPEND OpenFOAM_MISSING
       "headers src/*/lnInclude under WM_PROJECT_DIR or ${PFC_DEPS}/openfoam-1912 (scripts/install-deps unpacks them)")
endif()
if(NOT OpenFOAM_PROJECT_DIR)
  list(APPEND OpenFOAM_MISSING "the project folder with etc/controlDict (Debian: openfoam; or set WM_PROJECT_DIR)")
endif()
if(OpenFOAM_MISSING STREQUAL "")
  set(OpenFOAM_FOUND TRUE)
  set(OpenFOAM_VERSION 1912)
else()
  set(OpenFOAM_FOUND FALSE)
  string(REPLACE ";" ", " OpenFOAM_MISSING "${OpenFOAM_MISSING}")
endif()

# Compile flags that must match Debian's binary build (double precision, 32-bit labels).
set(OpenFOAM_DEFINITIONS OPENFOAM=1912 WM_DP WM_LABEL_SIZE=32 NoRepository)
function(openfoam_add_application target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;INCLUDES" ${ARGN})
  add_executable(${target} ${ARG_SOURCES})
  target_compile_definitions(${target} PRIVATE ${OpenFOAM_DEFINITIONS})
  target_compile_options(${target} PRIVATE -m64 -ftemplate-depth-100 -Wno-old-style-cast -Wno-deprecated-copy)
  set(incs ${OpenFOAM_SOURCE_DIR}/src/OpenFOAM/lnInclude ${OpenFOAM_SOURCE_DIR}/src/OSspecific/POSIX/lnInclude)
  foreach(inc ${ARG_INCLUDES})
    list(APPEND incs ${OpenFOAM_SOURCE_DIR}/src/${inc}/lnInclude)
  endforeach()
  target_include_directories(${target} SYSTEM PRIVATE ${incs})
  target_link_directories(${target} PRIVATE ${OpenFOAM_LIBRARY_DIR})
  target_link_options(${target} PRIVATE -Wl,--add-needed -Wl,--no-as-needed)
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} OpenFOAM dl m)
endfunction()
