#!/usr/bin/env python3
"""Checks that only the per-ISA kernels use instructions beyond the baseline.

The binary is built for the x86-64 baseline and its kernels once more per instruction set (src/isa/). A function
outside namespace ugvr::avx2 / ugvr::avx512 that touches a ymm or zmm register, or one in ugvr::avx2 that touches
a zmm register, would crash (illegal instruction) on a processor without those instructions: for example a
template instantiated in a kernel's region whose copy the linker kept for every caller. Usage:
check-isa-symbols.py BINARY_OR_OBJECT... ; exit status 1 with the offending functions listed.
"""
import re
import subprocess
import sys

FUNCTION = re.compile(r'^[0-9a-f]+ <(.*)>:$')


def offenders(path):
    listing = subprocess.run(['objdump', '-d', '-C', '--no-show-raw-insn', path], check=True,
                             capture_output=True, text=True).stdout
    found = {}
    name = None
    for line in listing.splitlines():
        m = FUNCTION.match(line)
        if m:
            name = m.group(1)
            continue
        if name is None:
            continue
        wide = '%zmm' in line or ('%ymm' in line)
        if not wide:
            continue
        in_avx512 = 'ugvr::avx512::' in name
        in_avx2 = 'ugvr::avx2::' in name
        if in_avx512 or (in_avx2 and '%zmm' not in line):
            continue
        found.setdefault(name, line.strip())
    return found


def main():
    bad = False
    for path in sys.argv[1:]:
        found = offenders(path)
        for name, line in sorted(found.items()):
            print(f'{path}: {name}: uses "{line}" outside its instruction set\'s kernels')
            bad = True
        if not found:
            print(f'{path}: vector instructions beyond the baseline only in ugvr::avx2 / ugvr::avx512 kernels')
    sys.exit(1 if bad else 0)


if __name__ == '__main__':
    main()
