# Writes OUT, a C++ file holding each file of DIR as a string constant named by
# its file name (report.html -> gecco::report::templates::report_html), so the binary needs no
# template files at run time.
file(GLOB TEMPLATES ${DIR}/*)
list(SORT TEMPLATES)
set(code "// Generated from ${DIR} by cmake/embed_templates.cmake; do not edit.\n#include <string_view>\nnamespace gecco::report::templates {\n")
foreach(f ${TEMPLATES})
  file(READ ${f} text)
  get_filename_component(name ${f} NAME)
  string(MAKE_C_IDENTIFIER ${name} id)
  string(FIND "${text}" ")gecco_template\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${f} contains the raw-string terminator )gecco_template\"")
  endif()
  string(APPEND code "extern const std::string_view ${id};\nconst std::string_view ${id} = R\"gecco_template(${text})gecco_template\";\n")
endforeach()
string(APPEND code "}  // namespace gecco::report::templates\n")
file(WRITE ${OUT} "${code}")
