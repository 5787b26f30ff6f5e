#!/usr/bin/env python3
"""Parses a Prometheus text-format page (file argv[1]) with the reference
parser of the Prometheus Python client (Debian python3-prometheus-client) and
prints what it read as one JSON document on stdout:
  {"families": [{"name", "type", "documentation",
                 "samples": [{"name", "labels", "value"}]}]}
Non-finite values are written as the strings "+Inf", "-Inf", "NaN" (JSON has
no numbers for them). Exit 1 with the parser's message on stderr when the
page does not parse."""
import json
import math
import sys

from prometheus_client.parser import text_string_to_metric_families


def value_of(number):
    if math.isnan(number):
        return "NaN"
    if math.isinf(number):
        return "+Inf" if number > 0 else "-Inf"
    return number


def main():
    with open(sys.argv[1], encoding="utf-8") as page_file:
        page = page_file.read()
    try:
        families = [
            {
                "name": family.name,
                "type": family.type,
                "documentation": family.documentation,
                "samples": [
                    {"name": sample.name, "labels": dict(sample.labels), "value": value_of(sample.value)}
                    for sample in family.samples
                ],
            }
            for family in text_string_to_metric_families(page)
        ]
    except Exception as error:  # the parser raises ValueError and others on a malformed page
        print(f"the page does not parse: {type(error).__name__}: {error}", file=sys.stderr)
        return 1
    json.dump({"families": families}, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main())
