#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Tests of the doc-test runner itself (run_docs.py): matching, markers, refresh, failure.

The end-to-end cases run pages against a stand-in `mpgc` (a shell script), so they test the
mechanism, not mpgc: a changed output must fail, a refresh must make it pass again and keep
what still matches, and an exit status must be checked."""
import os
import stat
import sys
import tempfile
import textwrap
import types
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_docs  # noqa: E402

E = run_docs.ELISION


class Align(unittest.TestCase):
    def test_exact(self):
        self.assertEqual(run_docs.align(["a", "b"], ["a", "b"], None)[0], 0)
        self.assertEqual(run_docs.align(["a", "b"], ["a", "c"], None)[0], 1)
        self.assertEqual(run_docs.align(["a"], ["a", "b"], None)[0], 1)
        self.assertEqual(run_docs.align(["a", "b"], ["a"], None)[0], 1)
        self.assertEqual(run_docs.align([], [], None)[0], 0)

    def test_trailing_white_space_ignored(self):
        self.assertEqual(run_docs.align(["a  "], ["a"], None)[0], 0)

    def test_elision_lines(self):
        self.assertEqual(run_docs.align(["a", E, "z"], ["a", "z"], None)[0], 0)
        self.assertEqual(run_docs.align(["a", E, "z"], ["a", "1", "2", "z"], None)[0], 0)
        self.assertEqual(run_docs.align([E], [], None)[0], 0)
        self.assertEqual(run_docs.align(["a", E, "z"], ["a", "1", "y"], None)[0], 1)

    def test_inline_elision(self):
        self.assertTrue(run_docs.line_matches(f"took {E} s", "took 0.25 s", None))
        self.assertTrue(run_docs.line_matches(f"took {E} s", "took  s", None))
        self.assertFalse(run_docs.line_matches(f"took {E} s", "took 0.25 ms", None))
        self.assertFalse(run_docs.line_matches("a.b", "axb", None))  # literal, not a regex

    def test_tolerance(self):
        absolute, relative = run_docs.parse_tolerance("0.01"), run_docs.parse_tolerance("1%")
        self.assertTrue(run_docs.line_matches("p = 0.53", "p = 0.535", absolute))
        self.assertFalse(run_docs.line_matches("p = 0.53", "p = 0.545", absolute))
        self.assertTrue(run_docs.line_matches("n = 200", "n = 201.9", relative))
        self.assertFalse(run_docs.line_matches("n = 200", "n = 202.1", relative))
        self.assertFalse(run_docs.line_matches("p = 0.53 nats", "p = 0.53 bits", absolute))
        self.assertFalse(run_docs.line_matches("arm_1 0.5", "arm_2 0.5", absolute))
        self.assertFalse(run_docs.line_matches("p = 0.53", "p = 0.53", None) is False)

    def test_merge_keeps_what_matches(self):
        edits, merged = run_docs.align(["head", E, "x = 1.00", "tail"],
                                       ["head", "1", "2", "x = 1.004", "new tail"],
                                       run_docs.parse_tolerance("0.01"))
        self.assertEqual(edits, 1)
        self.assertEqual(merged, ["head", E, "x = 1.00", "new tail"])

    def test_merge_of_an_inserted_and_a_dropped_line(self):
        _, merged = run_docs.align(["a", "b", "c"], ["a", "c", "d"], None)
        self.assertEqual(merged, ["a", "c", "d"])


class Parse(unittest.TestCase):
    def blocks(self, text):
        return run_docs.parse_blocks("p.md", textwrap.dedent(text).split("\n"))

    def test_console_commands_and_markers(self):
        (block,) = self.blocks("""\
            <!-- doc-test: exit=3; tolerance=1% -->
            ```console
            $ mpgc run g.mpg \\
                --seed 1
            out 1
            $ true
            ```
            """)
        self.assertEqual(block.markers, {"exit": "3", "tolerance": "1%"})
        commands = run_docs.console_commands(block)
        self.assertEqual([c.text for c in commands], ["mpgc run g.mpg \\\n    --seed 1", "true"])
        self.assertEqual([c.expected for c in commands], [["out 1"], []])
        self.assertEqual(commands[0].lineno, 3)

    def test_indented_block_in_a_list(self):
        (block,) = self.blocks("""\
            - item
              ```console
              $ echo x
              x
              ```
            """)
        self.assertEqual(block.lines, ["$ echo x", "x"])
        self.assertEqual(block.indent, 2)

    def test_refused_blocks(self):
        for text, message in [("```\nx\n```", "info string"),
                              ("```sh\nls\n```", "console"),
                              ("```text\nmpgc run g.mpg\n```", "synopsis")]:
            with self.assertRaisesRegex(run_docs.DocError, message):
                run_docs.classify(self.blocks(text)[0])
        with self.assertRaisesRegex(run_docs.DocError, "unknown doc-test marker"):
            self.blocks("<!-- doc-test: exitt=1 -->\n```console\n$ true\n```")
        with self.assertRaisesRegex(run_docs.DocError, "needs a reason"):
            self.blocks("<!-- doc-test: not-run -->\n```console\n$ true\n```")


FAKE_MPGC = """#!/bin/sh
# A stand-in for mpgc: `check [-W…|--no-library] F` passes unless F holds 'bad'; `say` prints
# its arguments and `fail N` exits N; `--help` lists two flags.
case "$1" in
  check) shift; case "$1" in -W*|--no-library) shift ;; esac
         if grep -q bad "$1"; then echo "$1:1:1: error: bad" >&2; exit 1; fi ;;
  say) shift; echo "$@" ;;
  fail) echo "failing" >&2; exit "$2" ;;
  *) echo "--seed -n" ;;
esac
"""


class EndToEnd(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.source = os.path.join(self.tmp.name, "repo")
        build = os.path.join(self.source, "build", "tools")
        os.makedirs(build)
        self.mpgc = os.path.join(build, "mpgc")
        with open(self.mpgc, "w") as f:
            f.write(FAKE_MPGC)
        os.chmod(self.mpgc, stat.S_IRWXU)

    def tearDown(self):
        self.tmp.cleanup()

    def run_page(self, text, update=False):
        with open(os.path.join(self.source, "page.md"), "w", encoding="utf-8") as f:
            f.write(textwrap.dedent(text))
        args = types.SimpleNamespace(source=self.source, build=os.path.join(self.source, "build"),
                                     bin=[self.mpgc], update=update, timeout=60)
        return run_docs.test_page("page.md", args)

    def page(self):
        with open(os.path.join(self.source, "page.md"), encoding="utf-8") as f:
            return f.read()

    def test_pass(self):
        ok, report = self.run_page(f"""\
            ```console
            $ mpgc say hello world
            hello world
            $ X=3; mpgc say "$X" {E}
            3 {E}
            ```
            ```console
            $ mpgc say "$X again"
            3 again
            $ test -x build/tools/mpgc && ls page.md
            page.md
            ```
            <!-- doc-test: exit=2 -->
            ```console
            $ mpgc fail 2
            failing
            ```
            <!-- doc-test: synopsis -->
            ```text
            mpgc sample G.mpg -n N --seed S
            ```
            <!-- doc-test: output-not-checked: illustrative -->
            ```console
            $ mpgc say something else
            something
            ```
            """)
        self.assertTrue(ok, report)

    def test_output_not_checked_still_checks_the_exit_status(self):
        ok, report = self.run_page("""\
            <!-- doc-test: output-not-checked: illustrative -->
            ```console
            $ mpgc fail 4
            ```
            """)
        self.assertFalse(ok)
        self.assertIn("exit status 4, expected 0", "\n".join(report))

    def test_changed_output_fails_and_refresh_fixes_it(self):
        text = f"""\
            Text.
            <!-- doc-test: tolerance=0.1 -->
            ```console
            $ mpgc say first 1.04
            first 1.0
            $ mpgc say second; mpgc say third
            {E}
            old line
            ```
            """
        ok, report = self.run_page(text)
        self.assertFalse(ok)
        self.assertIn("output differs", "\n".join(report))
        self.assertIn("+third", "\n".join(report))
        ok, report = self.run_page(text, update=True)
        self.assertTrue(ok, report)
        self.assertIn(f"first 1.0\n$ mpgc say second; mpgc say third\n{E}\nthird\n```", self.page())
        self.assertTrue(self.run_page(self.page())[0])

    def test_exit_status_is_checked_and_refreshed(self):
        ok, report = self.run_page("```console\n$ mpgc fail 3\nfailing\n```\n")
        self.assertFalse(ok)
        self.assertIn("exit status 3, expected 0", "\n".join(report))
        self.assertTrue(self.run_page(self.page(), update=True)[0])
        self.assertEqual(self.page(), "<!-- doc-test: exit=3 -->\n```console\n$ mpgc fail 3\n"
                                      "failing\n```\n")
        self.assertTrue(self.run_page(self.page())[0])

    def test_mpg_blocks_fragments_and_not_run(self):
        ok, report = self.run_page("""\
            ```mpg
            grammar bad
            ```
            <!-- doc-test: fragment -->
            ```mpg
            bad too, but a fragment
            ```
            <!-- doc-test: not-run: it would fail -->
            ```console
            $ mpgc fail 1
            ```
            <!-- doc-test: synopsis -->
            ```text
            mpgc sample G.mpg --seeds S
            ```
            """)
        self.assertFalse(ok)
        joined = "\n".join(report)
        self.assertIn("page.md:1: `mpgc check .doc-test/page_md_1.mpg`: exit status 1", joined)
        self.assertIn("+.doc-test/page_md_1.mpg:1:1: error: bad", joined)
        self.assertIn("'--seeds' is not in `mpgc sample --help`", joined)
        self.assertNotIn("page.md:5", joined)
        self.assertNotIn("page.md:9", joined)

    def test_excerpt(self):
        with open(os.path.join(self.source, "quoted.txt"), "w") as f:
            f.write("one\ntwo\nthree\nfour\n")
        self.assertTrue(self.run_page(
            f"<!-- doc-test: excerpt-of=quoted.txt -->\n```text\ntwo\n{E}\nfour\n```\n")[0])
        ok, report = self.run_page(
            "<!-- doc-test: excerpt-of=quoted.txt -->\n```text\ntwo\nfour\n```\n")
        self.assertFalse(ok)
        self.assertIn("not an excerpt of quoted.txt", "\n".join(report))

    def test_command_tables(self):
        table = "| command | what |\n|---|---|\n| `mpgc sample G.mpg {} \\| -n N` | sample |\n"
        self.assertTrue(self.run_page(table.format("--seed S"))[0])
        ok, report = self.run_page(table.format("--seeds S"))
        self.assertFalse(ok)
        self.assertIn("page.md:3: `mpgc sample --help`: '--seeds' is not in", "\n".join(report))

    def test_api_tables(self):
        with open(os.path.join(self.source, "lib.hpp"), "w") as f:
            f.write("int parse_demos(int);\n")
        with open(os.path.join(self.source, "lib.cpp"), "w") as f:
            f.write("static int helper() { return 0; }\n")
        table = "| header | what |\n|---|---|\n| `lib.hpp` | `parse_demos(x)`, `helper`{} |\n"
        self.assertTrue(self.run_page(table.format(""))[0])
        ok, report = self.run_page(table.format(", `read_demos`"))
        self.assertFalse(ok)
        self.assertIn("page.md:3: `read_demos` is not in lib.hpp", "\n".join(report))

    def test_the_scratch_copy_protects_the_source(self):
        self.assertTrue(self.run_page("```console\n$ rm page.md\n```\n")[0])
        self.assertTrue(os.path.exists(os.path.join(self.source, "page.md")))


if __name__ == "__main__":
    unittest.main()
