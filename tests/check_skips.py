#!/usr/bin/env python3
"""Checks the skipped tests of a ctest run against tests/allowed_skips.txt.

Reads ctest's JUnit file (ctest --output-junit FILE, CMake 3.21 or later; GoogleTest's skips are
ctest "Skipped" through the SKIP_REGULAR_EXPRESSION that gtest_discover_tests sets). Every skip is
printed with its reason. With CI=true a skip that no line of the list allows fails the check
(exit 1); elsewhere skips only print. Disabled tests (DISABLED_) are not skips. A JUnit file with
no test at all is an error too, like ctest --no-tests=error.

usage: check_skips.py JUNIT_XML [ALLOWED_LIST]
"""
import fnmatch
import os
import sys
import xml.etree.ElementTree as ElementTree

DEFAULT_LIST = os.path.join(os.path.dirname(os.path.abspath(__file__)), "allowed_skips.txt")


class CheckError(Exception):
    """Bad input: the message is one line naming the file."""


def read_allowed(path):
    """[(pattern, reason)] from the list; CheckError "path:line: ..." for a line without reason."""
    allowed = []
    try:
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
    except OSError as e:
        raise CheckError(f"{path}: cannot read the list of allowed skips ({e.strerror})")
    for number, line in enumerate(lines, 1):
        text = line.strip()
        if not text or text.startswith("#"):
            continue  # a '#' later in a line belongs to its reason
        fields = text.split(None, 1)
        if len(fields) < 2:
            raise CheckError(f"{path}:{number}: '{fields[0]}' has no reason after the pattern")
        allowed.append((fields[0], fields[1].strip()))
    return allowed


def skip_reason(system_out):
    """The GTEST_SKIP() message: the line after "<file>:<line>: Skipped" in the test's output."""
    lines = (system_out or "").splitlines()
    for i, line in enumerate(lines):
        if line.endswith(": Skipped") and i + 1 < len(lines):
            reason = lines[i + 1].strip()
            if reason and not reason.startswith("[  SKIPPED ]"):
                return reason
    return "no reason given"


def skipped_tests(junit_path):
    """[(test name, reason)] of the skipped tests; CheckError when the file has no test."""
    try:
        root = ElementTree.parse(junit_path).getroot()
    except (OSError, ElementTree.ParseError) as e:
        raise CheckError(f"{junit_path}: cannot read ctest's JUnit file ({e})")
    cases = list(root.iter("testcase"))
    if not cases:
        raise CheckError(f"{junit_path}: no tests ran")
    skipped = []
    for case in cases:
        if case.find("skipped") is None:
            continue  # run, failed, or disabled (status="disabled", no <skipped>)
        out = case.find("system-out")
        skipped.append((case.get("name", "?"), skip_reason(out.text if out is not None else "")))
    return skipped


def check(skipped, allowed, in_ci):
    """(report lines, number of skips not allowed)."""
    report = []
    refused = 0
    for name, reason in skipped:
        rule = next((r for p, r in allowed if fnmatch.fnmatchcase(name, p)), None)
        if rule is not None:
            report.append(f"skipped (allowed: {rule}): {name}: {reason}")
        elif in_ci:
            refused += 1
            report.append(f"skipped, NOT ALLOWED with CI=true: {name}: {reason}")
        else:
            report.append(f"skipped (outside CI): {name}: {reason}")
    return report, refused


def main(argv):
    if len(argv) not in (2, 3):
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    list_path = argv[2] if len(argv) == 3 else DEFAULT_LIST
    in_ci = os.environ.get("CI", "").lower() == "true"
    try:
        report, refused = check(skipped_tests(argv[1]), read_allowed(list_path), in_ci)
    except CheckError as e:
        print(f"check_skips: {e}", file=sys.stderr)
        return 2
    for line in report:
        print(f"check_skips: {line}")
    if refused:
        print(f"check_skips: {refused} test(s) skipped that {list_path} does not allow; with "
              "CI=true every test must run or be listed with its reason", file=sys.stderr)
        return 1
    print(f"check_skips: {len(report)} skipped, {'CI' if in_ci else 'not CI'}: OK")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
