# SPDX-License-Identifier: Apache-2.0
# Doc tests (run_docs.py): every command that README.md and docs/*.md show runs from a scratch
# copy of the repository with the built mpgc on PATH, and its output is compared with the page;
# one test per page (docs:README.md, docs:docs/tutorial.md, ...); scripts/refresh-docs.sh
# rewrites the outputs they show.
set(MPG_DOC_PYTHON /usr/bin/python3 CACHE FILEPATH "Debian's python3, for the doc tests")
if(TARGET mpgc AND EXISTS ${MPG_DOC_PYTHON})
  # Linked into the scratch copy's build/ and put on PATH; add a --bin for any binary a page runs.
  set(doc_bins --bin $<TARGET_FILE:mpgc>)
  file(GLOB doc_pages RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/docs/*.md)
  foreach(page ${doc_pages})
    add_test(NAME docs:${page}
             COMMAND ${MPG_DOC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_docs.py
                     --source ${PROJECT_SOURCE_DIR} --build ${PROJECT_BINARY_DIR} ${doc_bins}
                     ${page})
    set_tests_properties(docs:${page} PROPERTIES TIMEOUT 600 LABELS docs)
  endforeach()
  add_test(NAME docs:runner COMMAND ${MPG_DOC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_run_docs.py)
  set_tests_properties(docs:runner PROPERTIES LABELS docs)
elseif(TARGET mpgc)
  # Never skipped in silence: without Python the doc tests fail (scripts/install-deps.sh has it).
  message(WARNING "${MPG_DOC_PYTHON} not found: the doc tests cannot run (apt-get install python3)")
  add_test(NAME docs:python3-missing COMMAND ${CMAKE_COMMAND} -E false)
endif()
if(EXISTS ${MPG_DOC_PYTHON})
  add_test(NAME architecture:links
           COMMAND ${MPG_DOC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_link_graph.py
                   ${PROJECT_BINARY_DIR}/link_graph.txt ${PROJECT_SOURCE_DIR}/docs/architecture.md)
  set_tests_properties(architecture:links PROPERTIES LABELS docs)
endif()
