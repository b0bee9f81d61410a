#!/usr/bin/env python3
"""Instructions per call of named functions, from a callgrind output file.

Sums, over every call arc into a function whose demangled name starts with one of the given prefixes, the
number of calls and the inclusive instruction count (Ir) callgrind attributes to those calls, and prints
Ir / calls. Instruction counts do not depend on the machine's load, unlike wall-clock or CPU time.

    valgrind --tool=callgrind --callgrind-out-file=cg.out build/bin/bench_dynamics \
        --benchmark_filter='^rnea/panda$' --benchmark_min_time=0.05
    bench/callgrind_per_call.py cg.out 'ntvarm::rnea('
"""
import re
import sys


def per_call(path, prefixes):
    names = {}  # compressed id -> name
    totals = {p: [0, 0] for p in prefixes}  # prefix -> [calls, inclusive Ir]
    pending = None  # (prefix, calls) after a calls= line, waiting for its cost line
    target = None
    event_index = 0
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if line.startswith("events:"):
                event_index = line.split()[1:].index("Ir")
                continue
            if line.startswith("cfn=") or line.startswith("cfni="):
                m = re.match(r"cfni?=\((\d+)\)(?: (.*))?", line)
                if m:
                    if m.group(2) is not None:
                        names[m.group(1)] = m.group(2)
                    target = names.get(m.group(1), "")
                else:
                    target = line.split("=", 1)[1]
                continue
            if line.startswith("fn=") or line.startswith("fi=") or line.startswith("fe="):
                m = re.match(r"f[nie]=\((\d+)\)(?: (.*))?", line)
                if m and m.group(2) is not None and line.startswith("fn="):
                    names[m.group(1)] = m.group(2)
                continue
            if line.startswith("calls="):
                calls = int(line.split("=", 1)[1].split()[0])
                match = next((p for p in prefixes if target and target.startswith(p)), None)
                pending = (match, calls) if match else None
                continue
            if pending is not None:
                fields = line.split()
                cost = int(fields[1 + event_index]) if len(fields) > 1 + event_index else 0
                totals[pending[0]][0] += pending[1]
                totals[pending[0]][1] += cost
                pending = None
    return totals


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    for prefix, (calls, ir) in per_call(sys.argv[1], sys.argv[2:]).items():
        print(f"{prefix}\tcalls {calls}\tIr/call {ir / calls if calls else float('nan'):.1f}")


if __name__ == "__main__":
    main()
