#!/usr/bin/env python3
"""Shares of a `perf record` profile by the engine's source file each sample
comes from, inlined code included.

Why: the integration loop is one function with the right-hand side, the
stepper, the sampling and the statistics inlined into it, so `perf report`
by symbol gives one line for nearly all of a case. This maps each sample's
address through the binary's line tables (`addr2line -i`) to the innermost
inlined frame in crates/bearing-dynamics/src and counts the samples per
file (or per function with --functions). Line tables of optimised, inlined
code are approximate: read the shares to a few per cent.

    cargo build --release -p bearing-dynamics --example profile_case
    perf record -F 10000 -o target/perf.data target/release/examples/profile_case paper-6307-ball 60
    python3 scripts/perf_by_source.py target/release/examples/profile_case target/perf.data
"""

import argparse
import collections
import re
import subprocess
import sys
from pathlib import Path

SOURCE = "bearing-dynamics/src/"
MAPPING = re.compile(r"\[0x([0-9a-f]+)\(0x[0-9a-f]+\) @ 0x([0-9a-f]+) [^\]]*\]: r-xp (\S+)")


def text_segment_shift(binary):
    """The executable LOAD segment's virtual address minus its file offset."""
    headers = subprocess.run(["readelf", "-lW", binary], capture_output=True, text=True, check=True).stdout
    for line in headers.splitlines():
        fields = line.split()
        if fields[:1] == ["LOAD"] and "E" in fields[6:-1]:
            return int(fields[2], 16) - int(fields[1], 16)
    raise SystemExit(f"{binary}: no executable LOAD segment")


def sample_addresses(binary, data):
    """(addresses in the binary of the samples that fall in it, all samples)."""
    script = subprocess.run(
        ["perf", "script", "-i", data, "-F", "ip,dso", "--show-mmap-events"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    name = Path(binary).resolve()
    shift = text_segment_shift(binary)
    start = offset = None
    addresses, total = [], 0
    for line in script.splitlines():
        mapping = MAPPING.search(line)
        if mapping:
            if Path(mapping.group(3)).resolve() == name:
                start, offset = int(mapping.group(1), 16), int(mapping.group(2), 16)
            continue
        if line.startswith("PERF_RECORD") or not line.strip():
            continue
        total += 1
        ip, _, dso = line.strip().partition(" ")
        if start is not None and Path(dso.strip("()")).resolve() == name:
            addresses.append(int(ip, 16) - start + offset + shift)
    return addresses, total


def frames(binary, addresses):
    """{address: [(function, file:line), ...] innermost first}."""
    unique = sorted(set(addresses))
    text = "\n".join(hex(a) for a in unique) + "\n"
    lines = subprocess.run(
        ["addr2line", "-a", "-i", "-f", "-C", "-e", binary], input=text, capture_output=True, text=True, check=True
    ).stdout.splitlines()
    result, current, function = {}, None, None
    for line in lines:
        if re.fullmatch(r"0x[0-9a-f]+", line):
            current, function = int(line, 16), None
            result[current] = []
        elif function is None:
            function = line
        else:
            result[current].append((function, line))
            function = None
    return result


def label(stack, functions):
    for function, location in stack:
        if SOURCE in location:
            path = location.split(SOURCE, 1)[1].split(":")[0]
            return f"{path} {function.split('<')[0]}" if functions else path
    return "(the binary, outside bearing-dynamics)"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("binary", help="the profiled executable")
    parser.add_argument("data", help="perf.data of `perf record`")
    parser.add_argument("--functions", action="store_true", help="per inlined function, not per file")
    args = parser.parse_args()
    addresses, total = sample_addresses(args.binary, args.data)
    if not addresses:
        raise SystemExit(f"{args.data}: no sample in {args.binary}")
    stacks = frames(args.binary, addresses)
    counts = collections.Counter(label(stacks[a], args.functions) for a in addresses)
    counts["(outside the binary: kernel, libc)"] = total - len(addresses)
    for what, count in counts.most_common():
        print(f"{100 * count / total:6.2f} %  {what}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
