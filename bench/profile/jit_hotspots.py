#!/usr/bin/env python3
"""Where lavapipe's JIT-compiled kernels spend a frame's time, without Mesa debug builds.

llvmpipe compiles every kernel with LLVM into anonymous executable memory, which `perf`
sees only as addresses. This script runs a tileshade command, samples it with
`perf record`, copies the anonymous executable regions out of the live process
(/proc/PID/mem, while the command still runs), disassembles them with objdump and prints,
per region (roughly one per kernel, in the order lavapipe compiled them), its share of the
samples, the instruction mix weighted by samples, and the hottest instruction windows.

    python3 bench/profile/jit_hotspots.py --seconds 8 -- \
        ./target/release/tileshade bench --scene bench/peers/scenes/torus-200k.toml \
        --frames 200 --no-reference --no-graphics --no-charts -o prof-out

Needs `perf` (Debian `linux-perf`), `objdump` (binutils) and permission to read the
process's memory (root, or ptrace_scope 0). The command must run longer than
--warmup + --seconds. Samples land on the instruction after a slow one (skid): a load
that misses the cache shows as a hot instruction right after it.
"""
import argparse
import collections
import os
import re
import subprocess
import sys
import tempfile
import time


def exec_regions(pid):
    """(start, end) of the anonymous executable mappings of `pid`."""
    regions = []
    with open(f"/proc/{pid}/maps") as maps:
        for line in maps:
            fields = line.split()
            start, end = (int(x, 16) for x in fields[0].split("-"))
            if "x" in fields[1] and len(fields) < 6:
                regions.append((start, end))
    return regions


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--warmup", type=float, default=6.0, help="seconds before sampling starts")
    parser.add_argument("--seconds", type=float, default=8.0, help="seconds sampled")
    parser.add_argument("--windows", type=int, default=3, help="hot windows shown per region")
    parser.add_argument("--regions", type=int, default=6, help="regions shown")
    parser.add_argument("--listing", metavar="DIR",
                        help="also write each shown region's whole listing, samples per "
                             "instruction, to DIR/REGION.txt")
    parser.add_argument("command", nargs="+")
    args = parser.parse_args()

    work = tempfile.mkdtemp(prefix="jit-hotspots-")
    proc = subprocess.Popen(args.command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(args.warmup)
    if proc.poll() is not None:
        sys.exit("the command ended before sampling began; make it run longer")
    data = os.path.join(work, "perf.data")
    subprocess.run(["perf", "record", "-F", "2000", "-p", str(proc.pid), "-o", data, "--",
                    "sleep", str(args.seconds)], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    code = {}
    with open(f"/proc/{proc.pid}/mem", "rb") as mem:
        for start, end in exec_regions(proc.pid):
            mem.seek(start)
            code[start] = mem.read(end - start)
    proc.wait()

    script = subprocess.run(["perf", "script", "-i", data, "-F", "ip"], capture_output=True,
                            text=True, check=True).stdout
    samples = collections.Counter(int(line, 16) for line in script.split())
    total = sum(samples.values())
    per_region = collections.Counter()
    for ip, n in samples.items():
        for start, blob in code.items():
            if start <= ip < start + len(blob):
                per_region[start] += n
    print(f"{total} samples; {sum(per_region.values())} in JIT code "
          f"({100 * sum(per_region.values()) / max(total, 1):.1f}%)")
    for start, n in per_region.most_common(args.regions):
        path = os.path.join(work, f"{start:x}.bin")
        with open(path, "wb") as f:
            f.write(code[start])
        listing = subprocess.run(["objdump", "-D", "-b", "binary", "-mi386:x86-64",
                                  f"--adjust-vma={start}", path], capture_output=True,
                                 text=True, check=True).stdout
        lines = []
        for line in listing.splitlines():
            m = re.match(r"\s*([0-9a-f]+):\s+(?:[0-9a-f]{2} )+\s*(.*)", line)
            if m and m.group(2):
                ip = int(m.group(1), 16)
                lines.append((ip, samples.get(ip, 0), m.group(2)))
        if args.listing:
            os.makedirs(args.listing, exist_ok=True)
            with open(os.path.join(args.listing, f"{start:x}.txt"), "w") as out:
                for ip, n_ip, text in lines:
                    out.write(f"{ip:x} {n_ip:5d}  {text}\n")
        mix = collections.Counter()
        for _, n_ip, text in lines:
            mix[text.split()[0]] += n_ip
        print(f"\n== region {start:x} ({len(code[start])} bytes): {n} samples, "
              f"{100 * n / total:.1f}% of all")
        print("   mix: " + ", ".join(f"{op} {c}" for op, c in mix.most_common(10)))
        width = 32
        windows = [(sum(x[1] for x in lines[i:i + width]), i) for i in range(0, len(lines), width)]
        for weight, i in sorted(windows, reverse=True)[:args.windows]:
            print(f"   -- {weight} samples at {lines[i][0]:x}")
            for ip, n_ip, text in lines[i:i + width]:
                if n_ip:
                    print(f"      {ip:x} {n_ip:5d}  {text}")


if __name__ == "__main__":
    main()
