# cmake -DINPUT=FILE.js -DOUT=FILE.cpp -DNAME=kSymbol -P embed_js.cmake
# Writes a C++ file defining `const char NAME[]` holding the text of INPUT, for inlining into an
# HTML <script> element. Refuses text that could end that element early or that the raw string
# cannot hold.
file(READ "${INPUT}" text)
string(TOLOWER "${text}" lower)
foreach(bad "</script" "<!--")
  string(FIND "${lower}" "${bad}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "${INPUT} contains '${bad}' (at byte ${at}); it cannot be inlined in a <script> element")
  endif()
endforeach()
string(FIND "${text}" ")gaitgen_js\"" at)
if(NOT at EQUAL -1)
  message(FATAL_ERROR "${INPUT} contains the raw string's delimiter")
endif()
file(WRITE "${OUT}.tmp" "// Generated from ${INPUT} by embed_js.cmake; do not edit.\n"
  "#pragma GCC diagnostic ignored \"-Woverlength-strings\"\n"
  "extern const char ${NAME}[];\n"
  "const char ${NAME}[] = R\"gaitgen_js(${text})gaitgen_js\";\n")
file(RENAME "${OUT}.tmp" "${OUT}")
