#!/usr/bin/python3
"""Reads a JUnit XML file with junitparser (Debian's python3-junitparser, a real consumer of the
format) and prints one JSON object: the suites' totals and every case's name, classname, time
and outcome ("pass", "failure", "error", "skipped") with its type and message.
usage: junit_check.py FILE.xml     exit 0 when parsed, 2 when junitparser is missing, 1 otherwise"""
import json
import sys

try:
    from junitparser import JUnitXml, Failure, Error, Skipped
except ImportError:
    print("junitparser is not installed (Debian: python3-junitparser)", file=sys.stderr)
    sys.exit(2)

try:
    xml = JUnitXml.fromfile(sys.argv[1])
    suites = [xml] if xml._tag == "testsuite" else list(xml)
    out = {"suites": [], "cases": []}
    for s in suites:
        out["suites"].append({"name": s.name, "tests": s.tests, "failures": s.failures,
                              "errors": s.errors, "skipped": s.skipped, "time": s.time})
        for c in s:
            outcome, kind, message = "pass", None, None
            for r in c.result:
                if isinstance(r, Failure): outcome = "failure"
                elif isinstance(r, Error): outcome = "error"
                elif isinstance(r, Skipped): outcome = "skipped"
                kind, message = r.type, r.message
            out["cases"].append({"name": c.name, "classname": c.classname, "time": c.time,
                                 "outcome": outcome, "type": kind, "message": message,
                                 "system_out": c.system_out})
    print(json.dumps(out))
except Exception as e:  # a file junitparser cannot read
    print(f"junitparser: {e}", file=sys.stderr)
    sys.exit(1)
