#!/usr/bin/env python3
"""The skip guard of the test command (deploy/test.sh): lists every skipped test by name and
fails unless each skip gives a documented reason.

    check_skips.py CTEST_STDOUT LAST_TEST_LOG

CTEST_STDOUT is what `ctest` printed (its "The following tests did not run:" list names the
CTest entries that were skipped); LAST_TEST_LOG is the build's
Testing/Temporary/LastTest.log, which holds every entry's full output, where GoogleTest
("[  SKIPPED ] Suite.Name") and unittest ("test_x (...) ... skipped 'reason'") name the cases
they skipped and say why.

A skip is allowed only when its message carries one of the documented markers below (see the
README's "Skipped tests"); every other skip is an error, so a regression cannot hide as a quiet
"skipped". Exit status: 0 when every skip is documented, 1 otherwise, 2 on bad usage.
"""

import re
import sys
from typing import Dict, List, Tuple

# The documented reasons, as the fixed text a skip message must contain.
DOCUMENTED = {
    "[documented skip: ../shared absent]":
        "the optional ../shared data (YCB scans) is not checked out beside the repository",
    "[documented skip: sanitizer build]":
        "allocation counting replaces operator new, which AddressSanitizer owns",
}

ENTRY_START = re.compile(r"^\d+/\d+ Testing: (.+)$")
ENTRY_OUTPUT_END = "<end of output>"
NOT_RUN_LINE = re.compile(r"^\s*\d+ - (.+?) \((Skipped|Disabled|Not Run)\)\s*$")
GTEST_RUN = re.compile(r"^\[ RUN      \] (\S+)")
GTEST_SKIPPED = re.compile(r"^\[  SKIPPED \] (\S+) \(\d+ ms\)")


def entry_outputs(log_text: str) -> Dict[str, List[str]]:
    """CTest entry name -> its output(s) in LastTest.log (several when a test was repeated)."""
    outputs: Dict[str, List[str]] = {}
    name = None
    lines: List[str] = []
    inside = False
    for line in log_text.splitlines():
        start = ENTRY_START.match(line)
        if start and not inside:
            name = start.group(1).strip()
            continue
        if name is not None and not inside and line.startswith("Output:"):
            inside = True
            lines = []
            continue
        if inside and line.startswith("-" * 20) and not lines:
            continue  # the rule under "Output:"
        if inside and line.strip() == ENTRY_OUTPUT_END:
            outputs.setdefault(name, []).append("\n".join(lines))
            inside = False
            name = None
            continue
        if inside:
            lines.append(line)
    return outputs


def skipped_cases(output: str) -> List[Tuple[str, str]]:
    """(case name, skip message) for every GoogleTest or unittest case the output skipped."""
    cases = []
    lines = output.splitlines()
    run_at: Dict[str, int] = {}
    for i, line in enumerate(lines):
        run = GTEST_RUN.match(line)
        if run:
            run_at[run.group(1)] = i
            continue
        skipped = GTEST_SKIPPED.match(line)
        if skipped:
            case = skipped.group(1)
            first = run_at.get(case, i)
            cases.append((case, "\n".join(lines[first + 1:i])))
            continue
        if " ... skipped " in line:
            head, _, reason = line.partition(" ... skipped ")
            cases.append((head.strip(), reason.strip()))
    return cases


def documented(message: str) -> bool:
    return any(marker in message for marker in DOCUMENTED)


def check(ctest_stdout: str, log_text: str) -> List[str]:
    """The undocumented skips, one line each (empty when every skip is documented)."""
    outputs = entry_outputs(log_text)
    problems: List[str] = []
    seen_any = False
    # Entries CTest itself reports as not run.
    in_list = False
    for line in ctest_stdout.splitlines():
        if line.startswith("The following tests did not run:"):
            in_list = True
            continue
        if in_list:
            match = NOT_RUN_LINE.match(line)
            if not match:
                in_list = False
                continue
            name, status = match.group(1), match.group(2)
            seen_any = True
            text = "\n".join(outputs.get(name, []))
            if status != "Skipped":
                problems.append(f"{name}: {status}")
            elif not documented(text):
                problems.append(f"{name}: skipped without a documented reason")
            else:
                print(f"check_skips: {name}: skipped (documented)")
    # Cases skipped inside entries (GoogleTest, unittest), whether or not the entry passed.
    for name, texts in outputs.items():
        for text in texts:
            for case, message in skipped_cases(text):
                seen_any = True
                one_line = " ".join(message.split())[:200]
                if documented(message):
                    print(f"check_skips: {name}: {case}: skipped (documented): {one_line}")
                else:
                    problems.append(f"{name}: {case}: skipped: {one_line or '(no message)'}")
    if not seen_any:
        print("check_skips: no test was skipped")
    return problems


def main(argv: List[str]) -> int:
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[1], encoding="utf-8", errors="replace") as stream:
        ctest_stdout = stream.read()
    with open(argv[2], encoding="utf-8", errors="replace") as stream:
        log_text = stream.read()
    if "Testing:" not in log_text:
        print(f"check_skips: {argv[2]} holds no test output", file=sys.stderr)
        return 1
    problems = check(ctest_stdout, log_text)
    for problem in problems:
        print(f"check_skips: UNDOCUMENTED SKIP: {problem}", file=sys.stderr)
    if problems:
        print("check_skips: a skip is allowed only with one of the documented markers:",
              file=sys.stderr)
        for marker, reason in DOCUMENTED.items():
            print(f"  {marker}  ({reason})", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
