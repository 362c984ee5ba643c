# Finds libliggghts and its headers (Debian: liggghts, libliggghts-dev).
# Defines LIGGGHTS_FOUND, LIGGGHTS_LIBRARY, LIGGGHTS_INCLUDE_DIR, target LIGGGHTS::liggghts,
# and LIGGGHTS_MISSING (what is absent) when not found.
find_library(LIGGGHTS_LIBRARY NAMES liggghts)
find_path(LIGGGHTS_INCLUDE_DIR NAMES lammps.h library_cfd_coupling.h PATH_SUFFIXES liggghts)
set(LIGGGHTS_MISSING "")
if(NOT LIGGGHTS_LIBRARY)
  list(APPEND LIGGGHTS_MISSING "libliggghts.so (Debian: liggghts)")
endif()
if(NOT LIGGGHTS_INCLUDE_DIR OR NOT EXISTS "${LIGGGHTS_INCLUDE_DIR}/library_cfd_coupling.h")
  list(APPEND LIGGGHTS_MISSING "headers with library_cfd_coupling.h (Debian: libliggghts-dev)")
endif()
if(LIGGGHTS_MISSING STREQUAL "")
  set(LIGGGHTS_FOUND TRUE)
  if(NOT TARGET LIGGGHTS::liggghts)
    add_library(LIGGGHTS::liggghts UNKNOWN IMPORTED)
    set_target_properties(LIGGGHTS::liggghts PROPERTIES
      IMPORTED_LOCATION "${LIGGGHTS_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${LIGGGHTS_INCLUDE_DIR}")
  endif()
else()
  set(LIGGGHTS_FOUND FALSE)
  string(REPLACE ";" ", " LIGGGHTS_MISSING "${LIGGGHTS_MISSING}")
endif()
