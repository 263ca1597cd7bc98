# SPDX-License-Identifier: Apache-2.0
add_mpg_test(ir_test SOURCES ir_test.cpp files_test.cpp files_kinds_test.cpp DEPS mpg::ir)
