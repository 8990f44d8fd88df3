# Fails if a DDS vendor header is included outside common/bus/fastdds and common/bus/cyclonedds
# (cdr.hpp in common/bus may use fastcdr: CDR encoding is the bus's job).
file(GLOB_RECURSE sources
  ${ROOT}/common/*.hpp ${ROOT}/common/*.cpp ${ROOT}/common/*.h
  ${ROOT}/services/*.hpp ${ROOT}/services/*.cpp ${ROOT}/services/*.h
  ${ROOT}/tools/*.hpp ${ROOT}/tools/*.cpp)
set(bad "")
foreach(f IN LISTS sources)
  file(RELATIVE_PATH rel ${ROOT} ${f})
  if(rel MATCHES "^common/bus/(fastdds|cyclonedds)/" OR rel STREQUAL "common/bus/cdr.hpp")
    continue()
  endif()
  file(STRINGS ${f} lines REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"](fastdds/|fastrtps/|fastcdr/|dds/dds\\.h|dds/ddsi/|dds/ddsc/)")
  if(lines)
    string(APPEND bad "  ${rel}: ${lines}\n")
  endif()
endforeach()
if(bad)
  message(FATAL_ERROR "Vendor DDS headers outside common/bus backends:\n${bad}")
endif()
message(STATUS "checked ${CMAKE_ARGC} args; no vendor header outside common/bus backends")
