"""The report shows rounding-level residuals by class, so that it reads the same on every machine
(proofs_check.report.machine_independent)."""

from __future__ import annotations

import pytest

from proofs_check.report import ROUNDOFF_CLASSES, evidence_line, machine_independent


@pytest.mark.parametrize(("a", "b"), [("4.4e-16", "0.0e+00"), ("1.8e-15", "7.2e-12"),
                                      ("2.1e-09", "2.0e-09"), ("4.3e-10", "1.2e-07")])
def test_rounding_noise_of_one_class_reads_the_same(a, b):
    assert machine_independent(f"max |difference| {a}") == machine_independent(
        f"max |difference| {b}")


def test_classes_are_the_bounds_the_values_meet():
    for bound, text in ROUNDOFF_CLASSES:
        below = f"{bound / 3:.1e}"
        assert machine_independent(below) == text
    assert machine_independent("0.0e+00") == ROUNDOFF_CLASSES[0][1]
    assert machine_independent("-3.0e-17") == ROUNDOFF_CLASSES[0][1]


@pytest.mark.parametrize("text", ["6.67e-08", "1.08e-06", "3.2e-05", "1.8e+04", "1e-09",
                                  "tol 1e-10", "estimate 1.76e+03", "x1.0e-20", "2.5"])
def test_measured_numbers_and_thresholds_are_left_alone(text):
    # three significant digits (measured), positive exponents, bare thresholds, inside words
    assert machine_independent(text) == text


def test_evidence_line_applies_it():
    ev = {"kind": "property", "passed": True, "instances": 3,
          "summary": "code = printed (max |difference| 2.2e-16); gap 7.03"}
    assert evidence_line(ev) == ("property ok n=3: code = printed (max |difference| < 1e-10); "
                                 "gap 7.03")
