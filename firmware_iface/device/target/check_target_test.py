#!/usr/bin/env python3
"""check_target.py bites: against the real Cortex-M4F build, a budget one byte below each measure
fails naming it, a table whose measured column is stale fails, and a call graph with a cycle added
fails naming the recursion.

Usage: check_target_test.py BUILD_DIR DOC
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def run(build, doc):
    r = subprocess.run([sys.executable, os.path.join(HERE, "check_target.py"), build, doc], capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


def main():
    build, doc = sys.argv[1:]
    code, out = run(build, doc)
    assert code == 0, out
    measured = {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)\s+\d+$", out, re.M)}
    assert set(measured) == {"text", "data_bss", "stack", "state"}, out
    failures = 0
    with tempfile.TemporaryDirectory() as scratch:
        text = open(doc, encoding="utf-8").read()
        for name, value in measured.items():
            if value == 0:
                continue  # a budget of 0 below 0 cannot be written: data_bss stays within it by being 0
            tight = re.sub(rf"^(\| `{name}` \| [^|]+ \| )\d+( \|)", rf"\g<1>{value - 1}\2", text, flags=re.M)
            assert tight != text, name
            path = os.path.join(scratch, "firmware.md")
            open(path, "w", encoding="utf-8").write(tight)
            code, out = run(build, path)
            if code != 1 or not re.search(rf"^{name}\s+{value}\s+{value - 1}  OVER$", out, re.M):
                print(f"FAIL: a budget of {value - 1} for {name} was not refused:\n{out}")
                failures += 1
        stale = re.sub(r"^(\| `text` \| [^|]+ \| \d+ \| )\d+", rf"\g<1>{measured['text'] + 1}", text, flags=re.M)
        path = os.path.join(scratch, "stale.md")
        open(path, "w", encoding="utf-8").write(stale)
        code, out = run(build, path)
        if code != 1 or "bring its table up to date" not in out:
            print(f"FAIL: a table that states another text size was not refused:\n{out}")
            failures += 1
        cyclic = os.path.join(scratch, "build")
        shutil.copytree(os.path.join(build, "CMakeFiles"), os.path.join(cyclic, "CMakeFiles"))
        shutil.copy(os.path.join(build, "libldvd.a"), cyclic)
        for root, _, files in os.walk(cyclic):
            for f in files:
                if f == "crc32.c.ci":
                    with open(os.path.join(root, f), "a", encoding="utf-8") as ci:
                        # ldvd_encode_frame calls ldvd_crc32: a call back makes a cycle
                        ci.write('edge: { sourcename: "ldvd_crc32" targetname: "ldvd_encode_frame" label: "x" }\n')
        code, out = run(cyclic, doc)
        if code != 1 or "recursion: " not in out or "ldvd_crc32" not in out:
            print(f"FAIL: a cycle through ldvd_crc32 was not found:\n{out}")
            failures += 1
    print("check_target.py bites" if failures == 0 else f"{failures} checks of check_target.py failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
