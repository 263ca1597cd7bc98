# SPDX-License-Identifier: Apache-2.0
add_mpg_test(ir_test SOURCES ir_test.cpp DEPS mpg::ir)
