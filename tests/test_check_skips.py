"""The skip guard (check_skips.py) on synthetic CTest output and LastTest.log text: it names
every skipped entry and case, accepts the documented markers and rejects everything else."""

import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_skips  # noqa: E402


def entry(index: int, name: str, output: str) -> str:
    return (f"{index}/9 Testing: {name}\n{index}/9 Test: {name}\nCommand: \"/bin/{name}\"\n"
            f"Directory: /b\n\"{name}\" start time: Dec 15 05:03 UTC\nOutput:\n"
            f"{'-' * 58}\n{output}\n<end of output>\nTest time =   0.01 sec\n{'-' * 58}\n"
            f"Test Passed.\n\"{name}\" end time: Dec 15 05:03 UTC\n{'-' * 58}\n\n")


GTEST_PASS = "[ RUN      ] A.B\n[       OK ] A.B (0 ms)\n[  PASSED  ] 1 test."
GTEST_SKIP_DOCUMENTED = ("[ RUN      ] Ycb.Sign\n/src/ycb.cpp:19: Skipped\n"
                         "[documented skip: ../shared absent] no /x/ycb\n"
                         "[  SKIPPED ] Ycb.Sign (0 ms)\n[  PASSED  ] 0 tests.\n"
                         "[  SKIPPED ] 1 test, listed below:\n[  SKIPPED ] Ycb.Sign")
GTEST_SKIP_OTHER = ("[ RUN      ] Robots.Load\n/src/r.cpp:3: Skipped\nno robots in assets\n"
                    "[  SKIPPED ] Robots.Load (0 ms)\n[ RUN      ] Robots.Other\n"
                    "[       OK ] Robots.Other (1 ms)")
UNITTEST_SKIP = ("test_refine (__main__.RefineTest.test_refine) ... skipped 'Refine is not "
                 "wired'\ntest_ok (__main__.RefineTest.test_ok) ... ok")
CTEST_SKIPPED = ("100% tests passed, 0 tests failed out of 3\n\nThe following tests did not run:\n"
                 "\t  2 - ycb (Skipped)\n")


class CheckSkipsTest(unittest.TestCase):
    def test_no_skip_passes(self):
        log = entry(1, "a", GTEST_PASS)
        self.assertEqual(check_skips.check("100% tests passed", log), [])

    def test_documented_gtest_skip_and_ctest_skip_pass(self):
        log = entry(1, "a", GTEST_PASS) + entry(2, "ycb", GTEST_SKIP_DOCUMENTED)
        self.assertEqual(check_skips.check(CTEST_SKIPPED, log), [])

    def test_undocumented_gtest_case_is_named(self):
        log = entry(1, "robots", GTEST_SKIP_OTHER)
        problems = check_skips.check("100% tests passed", log)
        self.assertEqual(len(problems), 1)
        self.assertIn("robots: Robots.Load", problems[0])
        self.assertIn("no robots in assets", problems[0])

    def test_undocumented_unittest_case_is_named(self):
        problems = check_skips.check("", entry(1, "python_client", UNITTEST_SKIP))
        self.assertEqual(len(problems), 1)
        self.assertIn("python_client: test_refine", problems[0])

    def test_ctest_skip_without_marker_fails(self):
        ctest = "The following tests did not run:\n\t  3 - scale (Skipped)\n"
        problems = check_skips.check(ctest, entry(3, "scale", "exit 77, no reason given"))
        self.assertEqual(problems, ["scale: skipped without a documented reason"])

    def test_disabled_or_not_run_entries_fail(self):
        ctest = "The following tests did not run:\n\t  4 - old (Disabled)\n"
        self.assertEqual(check_skips.check(ctest, ""), ["old: Disabled"])

    def test_repeated_entries_are_all_read(self):
        log = entry(1, "robots", GTEST_PASS) + entry(1, "robots", GTEST_SKIP_OTHER)
        self.assertEqual(len(check_skips.check("", log)), 1)


if __name__ == "__main__":
    unittest.main(verbosity=2)
