# The bus: a vendor-neutral typed API (bus.hpp) over two backends. Only the backends include
# vendor headers. ece_bus_fastdds and ece_bus_cyclonedds each contain the common sources
# plus one backend, so an executable links exactly one vendor.

find_package(fastrtps REQUIRED)
find_package(CycloneDDS REQUIRED)

set(bus_common qos_topics.cpp participant_common.cpp bus.cpp)

# The vendor-neutral API (headers only): what the service runner compiles against before an
# executable picks its vendor by linking one backend.
add_library(ece_bus_api INTERFACE)
ece_include_interface(ece_bus_api INTERFACE HEADERS bus.hpp cdr.hpp messages.hpp participant.hpp qos.hpp topics.hpp)
target_link_libraries(ece_bus_api INTERFACE ece_core ece_msgs ece_idl Threads::Threads)

foreach(vendor IN LISTS ECE_VENDORS)
  add_library(ece_bus_${vendor} STATIC ${bus_common} ${vendor}/backend.cpp)
  target_link_libraries(ece_bus_${vendor} PUBLIC ece_bus_api)
  ece_warnings(ece_bus_${vendor})
endforeach()
target_link_libraries(ece_bus_fastdds PRIVATE fastrtps)
target_link_libraries(ece_bus_cyclonedds PRIVATE CycloneDDS::ddsc)
