# ece_require_node(NODE_DIR <dir> PACKAGES <npm package> ...): sets NODE to the node binary,
# or fails the calling CTest script saying what to install -- the third-party checks on
# Node.js never pass silently without it.
function(ece_require_node)
  cmake_parse_arguments(A "" "NODE_DIR" "PACKAGES" ${ARGN})
  find_program(NODE node)
  if(NOT NODE)
    message(FATAL_ERROR "FAIL: node is not on PATH. Install Node.js (apt-get install nodejs npm) and run "
                        "`npm ci --prefix tests/node` (deploy/test.sh does both).")
  endif()
  foreach(package IN LISTS A_PACKAGES)
    if(NOT EXISTS ${A_NODE_DIR}/node_modules/${package}/package.json)
      message(FATAL_ERROR "FAIL: ${A_NODE_DIR}/node_modules/${package} is missing: "
                          "run `npm ci --prefix tests/node` (deploy/test.sh does it).")
    endif()
  endforeach()
  set(NODE ${NODE} PARENT_SCOPE)
endfunction()
