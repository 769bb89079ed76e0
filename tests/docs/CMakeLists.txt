# SPDX-License-Identifier: Apache-2.0
# Every code block of README.md, docs/**/*.md and python_bindings/README.md is compiled, and run
# where it can run (docs/examples.md has the conventions).  tests/docs/snippets.py writes one
# translation unit per harness kind; the build compiles it at -O0 (a docs typo fails the build,
# pointing at the Markdown line through #line), the docs_snippets_* tests run the result.
if(NOT POLYVOL_PYTHON3)  # the extractor and the link checker are Python scripts (tests/CMakeLists.txt)
  message(WARNING "python3 not found: the docs' code blocks and links are not checked")
  return()
endif()
set(polyvol_docs_dir ${CMAKE_CURRENT_SOURCE_DIR})

# Every relative link in the Markdown files resolves; nothing names the founding documents'
# old locations (scripts/check-links.py).
add_test(NAME docs_links
         COMMAND ${POLYVOL_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check-links.py ${PROJECT_SOURCE_DIR})
# The house rules (docs/style.md): files of at most 800 lines, functions of at most 150 lines in
# src/vulkan, src/render and src/tools, no #include "../ (scripts/check-structure.py).
add_test(NAME code_structure COMMAND ${POLYVOL_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check-structure.py ${PROJECT_SOURCE_DIR})
file(GLOB_RECURSE polyvol_docs_md CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
list(APPEND polyvol_docs_md ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/python_bindings/README.md)

# kind=library of the fragments' harness (tests/docs/harness_<kind>.h)
set(polyvol_doc_kinds "program=polyvol::media" "medium=polyvol::shadergen")
if(TARGET polyvol_vulkan)
  list(APPEND polyvol_doc_kinds "vulkan_frame=polyvol::vulkan")
endif()
foreach(entry IN LISTS polyvol_doc_kinds)
  string(REPLACE "=" ";" entry ${entry})
  list(GET entry 0 kind)
  list(GET entry 1 lib)
  set(src ${CMAKE_CURRENT_BINARY_DIR}/docs_snippets_${kind}.cpp)
  add_custom_command(OUTPUT ${src}
    COMMAND ${POLYVOL_PYTHON3} ${polyvol_docs_dir}/snippets.py ${PROJECT_SOURCE_DIR} cpp ${kind} ${src}
    DEPENDS ${polyvol_docs_dir}/snippets.py ${polyvol_docs_md}
    COMMENT "Extracting the ${kind} code blocks of the docs" VERBATIM)
  add_executable(docs_snippets_${kind} ${src})
  target_include_directories(docs_snippets_${kind} PRIVATE ${polyvol_docs_dir})
  # -O0 keeps the compile to seconds; the harnesses run nothing heavy.
  target_compile_options(docs_snippets_${kind} PRIVATE -O0)
  target_link_libraries(docs_snippets_${kind} PRIVATE ${lib} polyvol::lut)  # MediumLut::build
  add_test(NAME docs_snippets_${kind} COMMAND docs_snippets_${kind})
  set_tests_properties(docs_snippets_${kind} PROPERTIES TIMEOUT 60)
  polyvol_label_tests(docs_snippets_${kind})
endforeach()

# Python blocks: run, each in a fresh interpreter and an empty directory, with the built module.
if(POLYVOL_PYTHON)
  add_test(NAME docs_snippets_python
           COMMAND ${Python_EXECUTABLE} ${polyvol_docs_dir}/snippets.py ${PROJECT_SOURCE_DIR} python
                   ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(docs_snippets_python PROPERTIES TIMEOUT 120
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
  polyvol_label_tests(docs_snippets_python)
endif()
# Shell blocks: syntax only (they install packages and build; the other tests run the tools).
add_test(NAME docs_snippets_shell COMMAND ${POLYVOL_PYTHON3} ${polyvol_docs_dir}/snippets.py
                                          ${PROJECT_SOURCE_DIR} shell)
polyvol_label_tests(docs_links code_structure docs_snippets_shell)
