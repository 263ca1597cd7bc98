# SPDX-License-Identifier: Apache-2.0
# tests/lsp/: the scripted LSP client (one session per example) and the protocol fuzz test, both
# speaking JSON-RPC to `mpgc lsp` through Debian's /usr/bin/python3.
if(NOT TARGET mpgc OR NOT EXISTS /usr/bin/python3)
  return()
endif()
file(GLOB_RECURSE MPG_LSP_EXAMPLES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*.mpg)
foreach(example ${MPG_LSP_EXAMPLES})
  get_filename_component(name ${example} NAME_WE)
  add_test(NAME lsp_session:${name}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/session_test.py
                   $<TARGET_FILE:mpgc> ${PROJECT_SOURCE_DIR} ${example})
  set_tests_properties(lsp_session:${name} PROPERTIES TIMEOUT 120)
endforeach()
add_test(NAME lsp_fuzz COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_test.py
                               $<TARGET_FILE:mpgc> ${PROJECT_SOURCE_DIR} 40)
set_tests_properties(lsp_fuzz PROPERTIES TIMEOUT 300)

# The editors' tests need node and `npm ci` in editors/vscode and editors/screenshot
# (scripts/install-editor-deps.sh), editor_monaco also chromium; without them they report SKIP
# (exit 77) instead of failing. editor_monaco writes its screenshot into the build folder.
add_test(NAME editor_tmgrammar COMMAND bash ${PROJECT_SOURCE_DIR}/editors/vscode/test/run.sh)
add_test(NAME editor_vsix COMMAND bash ${PROJECT_SOURCE_DIR}/editors/vscode/test/package.sh
                                  ${CMAKE_CURRENT_BINARY_DIR}/vsix)
add_test(NAME editor_monaco COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/editors/screenshot/monaco.py
                                   $<TARGET_FILE:mpgc> ${CMAKE_CURRENT_BINARY_DIR}/editors_hover.png)
# editor_emacs: emacs --batch (Debian's emacs-nox) fontifies every example with mpg-mode.el.
add_test(NAME editor_emacs COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/editors/emacs/test/run.py
                                  ${PROJECT_SOURCE_DIR})
set_tests_properties(editor_tmgrammar editor_vsix editor_monaco editor_emacs PROPERTIES
                     SKIP_RETURN_CODE 77 TIMEOUT 300)
