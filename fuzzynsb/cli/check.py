"""``fuzzynsb check CERT.json [RULES]``: re-check a certificate file, running no search.

Reads a ``certificate.json`` written by ``fuzzynsb verify --out``
(:class:`fuzzynsb.bounds.certfile.CertificateFile`), takes the design embedded in it (or
``RULES``, which must be the same design: the SHA-256 of its canonical ``rules.yaml`` text is
compared with the file's), and re-checks every proved statement in exact rational arithmetic
(:func:`fuzzynsb.bounds.certcheck.check_file`). Prints one line per statement (``--json``: one
JSON object with every verdict).

Exit codes: 0 every claimed statement holds; 1 one does not (the message names the first failed
condition: statement, cell, inequality); 2 the file is unreadable, malformed, or not about
``RULES``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from fuzzynsb.cli.commands import add_command
from fuzzynsb.cli.rules_args import add_rules_arguments
from fuzzynsb.errors import CertificateFileError

__all__ = ["register", "run"]


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``check`` subcommand."""
    p = add_command(sub, "check", run)
    p.add_argument("cert", metavar="CERT.json", help="certificate file (fuzzynsb verify --out)")
    p.add_argument(
        "rules",
        metavar="RULES",
        nargs="?",
        help="the design the file must be about (default: the design embedded in the file)",
    )
    add_rules_arguments(p)
    p.add_argument("--json", action="store_true", help="print the verdicts as one JSON object")


def run(args: argparse.Namespace) -> int:
    """Execute ``fuzzynsb check``."""
    from fuzzynsb.bounds.certcheck import check_file
    from fuzzynsb.bounds.certfile import CertificateFile, design_digest
    from fuzzynsb.cli.rules_args import load_rules_design
    from fuzzynsb.fuzzy.design import build_design
    from fuzzynsb.fuzzy.rules import parse_rules
    from fuzzynsb.fuzzy.spec import spec_to_yaml
    from fuzzynsb.io.jsontext import json_text, read_json
    from fuzzynsb.io.limits import MAX_CERTIFICATE_BYTES
    from fuzzynsb.io.yamldoc import parse_yaml_text

    path = Path(args.cert)
    data = read_json(
        path, max_bytes=MAX_CERTIFICATE_BYTES, error=CertificateFileError, what="certificate"
    )
    cf = CertificateFile.from_dict(data, source=str(path))
    if args.rules is not None:
        design = load_rules_design(args)
        if design_digest(spec_to_yaml(design.spec)) != cf.digest:
            raise CertificateFileError(
                f"the certificate is not about {args.rules}: its design digest"
                f" {cf.digest[:12]}... differs from the design's"
                f" {design_digest(spec_to_yaml(design.spec))[:12]}...",
                file=path,
                key="design.sha256",
                expected="a certificate made for this design (same --distance, if given)",
            )
    else:
        where = f"{path} (design.rules_yaml)"
        doc = parse_yaml_text(cf.design, Path(where), error=CertificateFileError)
        design = build_design(parse_rules(doc, source=where))
    result = check_file(cf, design)
    if args.json:
        print(json_text(result.to_dict()))
    else:
        print(f"{path}: N = {cf.robots}, dim = {cf.dim}, design {cf.digest[:12]}")
        for v in result.verdicts:
            detail = f" ({v.failures[0]})" if v.failures else ""
            print(f"  {v.statement:<11} {v.status}{detail}")
    if result.status != "valid":
        print(f"{path}: invalid: {result.first_failure}", file=sys.stderr)
        return 1
    return 0
