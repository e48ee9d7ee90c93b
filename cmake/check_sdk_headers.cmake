# Checks an installed SDK include tree: it holds exactly the public headers (PUBLIC, comma-separated, relative
# to INCLUDE_DIR), and every quoted #include in them names another installed header, so a plugin never needs
# an internal one. The plugin headers (PLUGIN, comma-separated) may include only each other, Eigen and the C/C++
# standard library: a plugin needs nothing else (no yaml-cpp, no ipbench library).
# Usage: cmake -DINCLUDE_DIR=... -DPUBLIC=a.hpp,b/c.hpp -DPLUGIN=b/c.hpp -P check_sdk_headers.cmake
string(REPLACE "," ";" public "${PUBLIC}")
string(REPLACE "," ";" plugin "${PLUGIN}")
list(SORT public)
file(GLOB_RECURSE installed RELATIVE ${INCLUDE_DIR} ${INCLUDE_DIR}/*)
list(SORT installed)
if(NOT installed STREQUAL public)
  message(FATAL_ERROR "installed SDK headers differ from the public list\n  installed: ${installed}\n  public:    ${public}")
endif()
foreach(h ${installed})
  file(STRINGS ${INCLUDE_DIR}/${h} lines REGEX "^#include \"")
  foreach(line ${lines})
    string(REGEX REPLACE "^#include \"([^\"]+)\".*" "\\1" inc "${line}")
    if(NOT EXISTS ${INCLUDE_DIR}/${inc})
      message(FATAL_ERROR "${h} includes \"${inc}\", which is not a public SDK header")
    endif()
  endforeach()
endforeach()
foreach(h ${plugin})
  file(STRINGS ${INCLUDE_DIR}/${h} lines REGEX "^[ \t]*#[ \t]*include")
  foreach(line ${lines})
    string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"].*" "\\1" inc "${line}")
    list(FIND plugin ${inc} own)
    # Eigen/..., a C++ standard header (<vector>), or one of the C headers the ABI uses.
    if(own EQUAL -1 AND NOT inc MATCHES "^Eigen/[A-Za-z]+$" AND NOT inc MATCHES "^[a-z_]+$" AND
       NOT inc MATCHES "^(stddef|stdint)\\.h$")
      message(FATAL_ERROR "plugin header ${h} includes <${inc}>: the plugin SDK may use only its own headers, "
                          "Eigen and the standard library")
    endif()
  endforeach()
endforeach()
message(STATUS "SDK headers: ${installed}")
