# The bus: a vendor-neutral typed API (bus.hpp) over two backends. Only the backends include
# vendor headers. ece_bus_fastdds and ece_bus_cyclonedds each contain the common sources
# plus one backend, so an executable links exactly one vendor.

find_package(fastrtps REQUIRED)
find_package(CycloneDDS REQUIRED)

set(ECE_DDS_CONFIG_DIR "${CMAKE_SOURCE_DIR}/deploy/dds" CACHE PATH "Folder with the DDS profiles (<profile>/fastdds.xml, cyclonedds.xml)")
set(bus_common qos_topics.cpp participant_common.cpp bus.cpp)

foreach(vendor IN LISTS ECE_VENDORS)
  add_library(ece_bus_${vendor} STATIC ${bus_common} ${vendor}/backend.cpp)
  target_include_directories(ece_bus_${vendor} PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(ece_bus_${vendor} PUBLIC ece_msgs ece_idl Threads::Threads)
  target_compile_definitions(ece_bus_${vendor} PRIVATE ECE_DDS_CONFIG_DIR="${ECE_DDS_CONFIG_DIR}")
  ece_warnings(ece_bus_${vendor})
endforeach()
target_link_libraries(ece_bus_fastdds PRIVATE fastrtps)
target_link_libraries(ece_bus_cyclonedds PRIVATE CycloneDDS::ddsc)
