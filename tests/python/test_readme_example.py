#!/usr/bin/python3
"""Runs the Python example of README.md, so that it stays true: every
```python block, in order, in a scratch folder holding the flight.h5 it
reads (a short simulated flight, converted by the CLI)."""

import os
import re
import subprocess
import sys
import tempfile

BINARY = os.environ["PLTRACK_BINARY"]
README = os.path.join(os.environ["PLTRACK_SOURCE_DIR"], "README.md")


def main():
    with open(README) as f:
        blocks = re.findall(r"```python\n(.*?)```", f.read(), re.S)
    if not blocks:
        sys.exit("README.md has no ```python example")
    with tempfile.TemporaryDirectory(prefix="pltrack-readme-") as d:
        subprocess.run([BINARY, "simulate", "powerline-flight", "--seed", "1", "--duration", "2",
                        "--out", os.path.join(d, "flight.bin")], check=True, capture_output=True)
        subprocess.run([BINARY, "convert", "--quiet", os.path.join(d, "flight.bin"), os.path.join(d, "flight.h5")],
                       check=True)
        os.chdir(d)
        for code in blocks:
            exec(compile(code, README, "exec"), {"__name__": "__readme__"})
    print("README example ran:", len(blocks), "block(s)")


if __name__ == "__main__":
    main()
