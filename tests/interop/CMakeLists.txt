# Interop: every pair of vendors (publisher vendor -> subscriber vendor), real processes.
foreach(vendor IN LISTS ECE_VENDORS)
  add_executable(ece_interop_peer_${vendor} peer.cpp)
  target_link_libraries(ece_interop_peer_${vendor} PRIVATE ece_bus_${vendor} ece_idl CLI11::CLI11)
  ece_warnings(ece_interop_peer_${vendor})
endforeach()

set(domain 110)
foreach(pub IN LISTS ECE_VENDORS)
  foreach(sub IN LISTS ECE_VENDORS)
    set(P $<TARGET_FILE:ece_interop_peer_${pub}>)
    set(S $<TARGET_FILE:ece_interop_peer_${sub}>)
    set(run ${CMAKE_CURRENT_SOURCE_DIR}/run_pair.sh)
    math(EXPR d0 "${domain}")
    math(EXPR d1 "${domain} + 1")
    math(EXPR d2 "${domain} + 2")
    math(EXPR d3 "${domain} + 3")
    add_test(NAME interop_all_types_${pub}_to_${sub}
      COMMAND ${run} ${d0} ${P} pub-all --seed 7 --count 3 --timeout 30 -- ${S} sub-all --seed 7 --count 3 --timeout 25)
    add_test(NAME interop_10mb_cloud_${pub}_to_${sub}
      COMMAND ${run} ${d1} ${P} pub-big --timeout 60 -- ${S} sub-big --timeout 50)
    add_test(NAME interop_request_reply_${sub}_client_${pub}_server
      COMMAND ${run} ${d2} ${P} server --timeout 60 -- ${S} client --count 20 --timeout 20)
    add_test(NAME interop_ros2_pointcloud2_${pub}_to_${sub}
      COMMAND ${run} ${d3} ${P} ros-pub --timeout 20 -- ${S} ros-sub --timeout 20)
    set_tests_properties(interop_all_types_${pub}_to_${sub} interop_10mb_cloud_${pub}_to_${sub}
      interop_request_reply_${sub}_client_${pub}_server interop_ros2_pointcloud2_${pub}_to_${sub}
      PROPERTIES LABELS interop TIMEOUT 120)
    math(EXPR domain "${domain} + 4")
  endforeach()
endforeach()

# Raw samples' source fields (writer GUID as discovered, vendor, sequence numbers 1..n) for
# every pair of vendors, real processes (domains 126-129).
set(domain 126)
foreach(pub IN LISTS ECE_VENDORS)
  foreach(sub IN LISTS ECE_VENDORS)
    add_test(NAME interop_source_${pub}_to_${sub}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_pair.sh ${domain}
              $<TARGET_FILE:ece_interop_peer_${pub}> pub-source --count 20 --timeout 30 --
              $<TARGET_FILE:ece_interop_peer_${sub}> sub-source --count 20 --writer-vendor ${pub} --timeout 20)
    set_tests_properties(interop_source_${pub}_to_${sub} PROPERTIES LABELS interop TIMEOUT 120)
    math(EXPR domain "${domain} + 1")
  endforeach()
endforeach()
