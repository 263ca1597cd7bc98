# SPDX-License-Identifier: Apache-2.0
add_mpg_test(util_test SOURCES files_test.cpp files_kinds_test.cpp DEPS mpg::util)
