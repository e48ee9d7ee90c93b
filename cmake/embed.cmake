# Writes the content of IN as a C++ raw string constant named VAR into OUT.
file(READ ${IN} content)
file(WRITE ${OUT} "#pragma once\n// Generated from ${IN}; edit that file instead.\ninline constexpr const char* ${VAR} = R\"ipbench_embed(${content})ipbench_embed\";\n")
