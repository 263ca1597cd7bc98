# SPDX-License-Identifier: Apache-2.0
add_mpg_test(frontend_test SOURCES parser_test.cpp check_test.cpp roundtrip_test.cpp sugar_test.cpp
             expr_print_test.cpp
             DEPS mpg::frontend mpg::stdlib mpg::ir mpg::grammar taocpp::pegtl)
