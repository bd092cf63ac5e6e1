"""Validation of railedu against the seed papers and the closed forms (docs/validation.md).

    report = run_validation(reduced=False)       # every check; reduced=True: the tests' subset
    write_markdown(report, "docs/validation.md")
    main()                                       # both, and a summary on stdout (``railedu validate``)

One module per source: ``closed_forms`` (Winkler static, moving load, critical speed),
``zakeri2020`` (seed 002, Tables 2-5), ``field001`` (seed 001), ``seed000`` (seed 000);
``report`` holds the rows and writes the Markdown.  The report is generated from the code,
never edited by hand.
"""
from __future__ import annotations

import sys
import time

from railedu.validation.report import Report, Row, Section, to_markdown, write_markdown

__all__ = ["run_validation", "main", "Report", "Row", "Section", "write_markdown", "to_markdown"]


def run_validation(reduced: bool = False) -> Report:
    """Run every validation section; ``reduced`` runs the quick subset the tests check."""
    from railedu.validation import closed_forms, field001, seed000, zakeri2020
    t0 = time.perf_counter()
    sections = tuple(m.section(reduced) for m in (closed_forms, zakeri2020, field001, seed000))
    return Report(sections, reduced, time.perf_counter() - t0)


def main(out_path="docs/validation.md", reduced: bool = False) -> int:
    """Run the validation, write the Markdown report, print a summary; 0 unless a row fails unexplained."""
    report = run_validation(reduced)
    path = write_markdown(report, out_path)
    print(f"railedu validate: {report.n_passed} of {len(report.rows)} rows pass, "
          f"{len(report.failed)} fail ({len(report.unexplained)} unexplained); wrote {path} "
          f"in {report.runtime_s:.0f} s")
    for r in report.failed:
        print(f"  FAIL {r.name}: {r.note or 'no explanation'}", file=sys.stderr)
    return 0 if not report.unexplained else 1
