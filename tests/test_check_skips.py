"""tests/check_skips.py on ctest 3.25 JUnit output (the shapes below are what Debian 12's ctest
writes for a GoogleTest skip, a pass, a disabled test and a SKIP_RETURN_CODE skip) and on the
repo's own list. Run by ctest as CheckSkips.SelfTest (tests/skips.cmake)."""
import os
import tempfile
import unittest

import check_skips

JUNIT = """<?xml version="1.0" encoding="UTF-8"?>
<testsuite name="(empty)" tests="4" failures="0" disabled="1" skipped="2" hostname="" time="0"
	timestamp="2026-12-17T01:51:48">
	<testcase name="egl.Assets.ScanRenders" classname="egl.Assets.ScanRenders" time="0.12"
	 status="notrun">
		<skipped message="SKIP_REGULAR_EXPRESSION_MATCHED"/>
		<system-out>Running main() from ./googletest/src/gtest_main.cc
[ RUN      ] Assets.ScanRenders
/work/main/tests/test_gltf_render.cpp:160: Skipped
../shared/assets is absent: the third-party glTF files live outside the repo
[  SKIPPED ] Assets.ScanRenders (0 ms)
</system-out>
	</testcase>
	<testcase name="Cli.EglAndOsmesaRenderTheDefaultHeadAlike"
	 classname="Cli.EglAndOsmesaRenderTheDefaultHeadAlike" time="0.1" status="notrun">
		<skipped message="SKIP_REGULAR_EXPRESSION_MATCHED"/>
		<system-out>/work/main/tests/test_cli.cpp:91: Skipped
this build has no OSMesa platform
[  SKIPPED ] Cli.EglAndOsmesaRenderTheDefaultHeadAlike (0 ms)
</system-out>
	</testcase>
	<testcase name="egl.Suite.Passes" classname="egl.Suite.Passes" time="0.2" status="run">
		<system-out>[       OK ] Suite.Passes (0 ms)
</system-out>
	</testcase>
	<testcase name="ReferenceRenderer.DefaultHeadAt800x480"
	 classname="ReferenceRenderer.DefaultHeadAt800x480" time="0" status="disabled">
		<system-out>Disabled</system-out>
	</testcase>
	<testcase name="Exit.Code77" classname="Exit.Code77" time="0.1" status="notrun">
		<skipped message="SKIP_RETURN_CODE=77"/>
		<system-out></system-out>
	</testcase>
</testsuite>
"""

EMPTY_JUNIT = """<?xml version="1.0" encoding="UTF-8"?>
<testsuite name="(empty)" tests="0" failures="0" disabled="0" skipped="0" time="0"></testsuite>
"""

ALLOWED = """# a comment
Cli.EglAndOsmesaRenderTheDefaultHeadAlike  needs OSMesa (Mesa 25.1 dropped it)
Exit.*  exits 77 where the thing is absent # the hash is part of the reason
"""


class CheckSkipsTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.dir.cleanup()

    def write(self, name, text):
        path = os.path.join(self.dir.name, name)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        return path

    def test_skips_are_found_with_their_gtest_reason_and_disabled_tests_are_not_skips(self):
        skipped = check_skips.skipped_tests(self.write("j.xml", JUNIT))
        self.assertEqual(skipped, [
            ("egl.Assets.ScanRenders",
             "../shared/assets is absent: the third-party glTF files live outside the repo"),
            ("Cli.EglAndOsmesaRenderTheDefaultHeadAlike", "this build has no OSMesa platform"),
            ("Exit.Code77", "no reason given"),
        ])

    def test_in_ci_an_unlisted_skip_fails_and_listed_ones_pass(self):
        skipped = check_skips.skipped_tests(self.write("j.xml", JUNIT))
        allowed = check_skips.read_allowed(self.write("allowed.txt", ALLOWED))
        report, refused = check_skips.check(skipped, allowed, in_ci=True)
        self.assertEqual(refused, 1)
        self.assertEqual(report[0], "skipped, NOT ALLOWED with CI=true: egl.Assets.ScanRenders: "
                         "../shared/assets is absent: the third-party glTF files live outside "
                         "the repo")
        self.assertTrue(report[1].startswith("skipped (allowed: needs OSMesa"), report[1])
        self.assertTrue(report[2].startswith("skipped (allowed: exits 77 where the thing is "
                                             "absent # the hash"), report[2])

    def test_outside_ci_every_skip_only_prints_why(self):
        skipped = check_skips.skipped_tests(self.write("j.xml", JUNIT))
        report, refused = check_skips.check(skipped, [], in_ci=False)
        self.assertEqual(refused, 0)
        self.assertEqual(report[0], "skipped (outside CI): egl.Assets.ScanRenders: "
                         "../shared/assets is absent: the third-party glTF files live outside "
                         "the repo")

    def test_main_exit_codes_follow_the_ci_variable(self):
        junit = self.write("j.xml", JUNIT)
        allowed = self.write("allowed.txt", ALLOWED)
        saved = os.environ.get("CI")
        try:
            os.environ["CI"] = "true"
            self.assertEqual(check_skips.main(["check_skips.py", junit, allowed]), 1)
            os.environ["CI"] = "false"
            self.assertEqual(check_skips.main(["check_skips.py", junit, allowed]), 0)
            self.assertEqual(check_skips.main(["check_skips.py", self.write("e.xml", EMPTY_JUNIT),
                                               allowed]), 2)
        finally:
            if saved is None:
                os.environ.pop("CI", None)
            else:
                os.environ["CI"] = saved

    def test_a_line_without_a_reason_is_refused_by_line_number(self):
        path = self.write("bad.txt", "# ok\n\negl.Some.Test\n")
        with self.assertRaises(check_skips.CheckError) as caught:
            check_skips.read_allowed(path)
        self.assertEqual(str(caught.exception),
                         f"{path}:3: 'egl.Some.Test' has no reason after the pattern")

    def test_a_file_with_no_tests_is_an_error(self):
        with self.assertRaises(check_skips.CheckError):
            check_skips.skipped_tests(self.write("e.xml", EMPTY_JUNIT))

    def test_the_repos_list_parses_and_every_line_has_a_reason(self):
        allowed = check_skips.read_allowed(check_skips.DEFAULT_LIST)
        self.assertGreater(len(allowed), 0)
        # The shared-asset tests must run on CI (../shared/assets is there), so none is listed.
        for name in ("SharedAssets.LeePerrySmithLoads", "egl.SharedAssetRenderTest.ScanRenders",
                     "osmesa.SharedAssetRenderTest.ScanRenders"):
            rule = next((r for p, r in allowed if check_skips.fnmatch.fnmatchcase(name, p)), None)
            self.assertIsNone(rule, name)


if __name__ == "__main__":
    unittest.main()
