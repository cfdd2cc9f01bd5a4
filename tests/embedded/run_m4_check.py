#!/usr/bin/env python3
"""Run the Cortex-M4 checks under QEMU and hold them to lib/README.md's budget.

For each OPTRI_MAX_VIEWS V given, runs build/m4-V/optri_m4_check.elf on
qemu-system-arm -M mps2-an386 -cpu cortex-m4 (semihosting, -icount shift=0),
requires its own checks to pass, measures the flash of optri_m4_min.elf, and
compares every entry point's deepest stack -- painted during the run, and
added up along GCC's call graph (stack_graph.py) -- with the "Stack budget"
table of lib/README.md: either above its budget fails the test.  Missing tools or
firmware fail it too (nothing is skipped).  --table prints the measured
rows in the README's form.
"""
import argparse
import glob
import os
import re
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import stack_graph  # noqa: E402

QEMU = ["qemu-system-arm", "-M", "mps2-an386", "-cpu", "cortex-m4", "-nographic",
        "-monitor", "none", "-serial", "none", "-semihosting-config", "enable=on,target=native",
        "-icount", "shift=0"]


def read_budget(readme):
    """{entry point: {V: bytes}} from the table under '### Stack budget'."""
    text = open(readme, encoding="utf-8").read()
    m = re.search(r"^### Stack budget\n(.*?)(?=^#)", text, re.S | re.M)
    if not m:
        sys.exit(f"run_m4_check: no '### Stack budget' section in {readme}")
    rows = [l for l in m.group(1).splitlines() if l.startswith("|")]
    head = [c.strip() for c in rows[0].strip("|").split("|")]
    views = [int(re.sub(r"\D", "", h)) for h in head[1:]]
    budget = {}
    for row in rows[2:]:
        cells = [c.strip() for c in row.strip("|").split("|")]
        name = cells[0].strip("`")
        budget[name] = {v: int(re.sub(r"[^\d]", "", c.split("/")[-1])) for v, c in zip(views, cells[1:])}
    return budget


def run(build, v):
    elf = os.path.join(build, f"m4-{v}", "optri_m4_check.elf")
    if not os.path.isfile(elf):
        return None, f"{elf} was not built (is arm-none-eabi-gcc installed? apt-get install " \
                     "gcc-arm-none-eabi libnewlib-arm-none-eabi)"
    t0 = time.monotonic()
    try:
        p = subprocess.run(QEMU + ["-kernel", elf], capture_output=True, text=True, timeout=240,
                           stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        return None, f"V={v}: QEMU did not finish in 240 s"
    out = p.stdout + p.stderr
    res = {"seconds": time.monotonic() - t0, "stack": {}, "cycles": {}, "out": out}
    for line in out.splitlines():
        if m := re.match(r"m4: stack (\S+) (\d+)$", line):
            res["stack"][m.group(1)] = int(m.group(2))
        elif m := re.match(r"m4: cycles (\d+) views (\d+)", line):
            res["cycles"][int(m.group(1))] = int(m.group(2))
        elif m := re.match(r"m4: sizeof optri_rig_t (\d+) optri_result_t (\d+) optri_options_t (\d+)", line):
            res["sizeof"] = tuple(int(g) for g in m.groups())
        elif m := re.match(r"m4: (\d+) passed, (\d+) failed$", line):
            res["passed"], res["failed"] = int(m.group(1)), int(m.group(2))
    if p.returncode != 0 or res.get("failed", 1) != 0 or not res.get("passed"):
        return res, f"V={v}: the emulated checks failed (QEMU exit {p.returncode})"
    size = subprocess.run(["arm-none-eabi-size", "-A", os.path.join(build, f"m4-{v}", "optri_m4_min.elf")],
                          capture_output=True, text=True)
    sections = dict((l.split()[0], int(l.split()[1])) for l in size.stdout.splitlines()[2:]
                    if len(l.split()) >= 2 and l.split()[1].isdigit())
    res["flash"] = sum(sections.get(s, 0) for s in (".text", ".ARM.exidx", ".data"))
    ci = glob.glob(os.path.join(build, f"m4-{v}", "lib", "**", "*.ci"), recursive=True)
    if not ci:
        return res, f"V={v}: no call graph (.ci files) under {build}/m4-{v}/lib"
    # optri_rig_triangulate/paper: the function is the part before the slash.
    res["graph"] = stack_graph.bounds(ci, sorted({n.split("/")[0] for n in res["stack"]}))
    return res, None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--readme", required=True)
    ap.add_argument("--views", type=int, nargs="+", required=True)
    ap.add_argument("--table", action="store_true", help="print the measured README rows")
    args = ap.parse_args()
    errors = []
    for tool in ("qemu-system-arm", "arm-none-eabi-size"):
        if not shutil.which(tool):
            errors.append(f"{tool} is not installed (apt-get install qemu-system-arm gcc-arm-none-eabi)")
    budget = read_budget(args.readme)
    results = {}
    if not errors:
        for v in args.views:
            res, err = run(args.build, v)
            if err:
                errors.append(err)
                if res:
                    print(res["out"])
                continue
            results[v] = res
            print(f"V={v}: {res['passed']} checks passed in {res['seconds']:.1f} s; flash {res['flash']} B; "
                  f"sizeof rig/result/options {res['sizeof']}; cycles a point {res['cycles']}")
            for name, depth in res["stack"].items():
                b = budget.get(name, {}).get(v)
                g = res["graph"][name.split("/")[0]]
                if b is None:
                    errors.append(f"V={v}: {name} has no budget in {args.readme}")
                elif depth > b:
                    errors.append(f"V={v}: {name} took {depth} B of stack, over its budget of {b} B")
                elif g > b:
                    errors.append(f"V={v}: {name} may take {g} B of stack along its call graph, "
                                  f"over its budget of {b} B")
                print(f"  stack {name:32s} {depth:7d} B painted, {g:7d} B call graph (budget {b})")
    if args.table and results:
        vs = sorted(results)
        print("| entry point | " + " | ".join(f"V = {v}" for v in vs) + " |")
        for name in results[vs[0]]["stack"]:
            print(f"| `{name}` | " + " | ".join(
                f'{results[v]["stack"][name]} / {results[v]["graph"][name.split("/")[0]]}' for v in vs) + " |")
        print("flash " + " ".join(str(results[v]["flash"]) for v in vs))
    for e in errors:
        print("FAIL " + e)
    checks = sum(r["passed"] for r in results.values())
    print(f"embedded: {checks} passed, {len(errors)} failed")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
