#!/bin/sh
# Writes README.md's option tables from the option table itself (tools/options/option_table.h):
# every block between "<!-- canopy help --markdown NAME -->" and "<!-- end of generated options -->"
# becomes the output of `canopy help --markdown NAME`. tests/test_cli_help.cpp fails while they
# differ. Usage: tools/readme_options.sh [CANOPY_BINARY]   (default build/canopy; from the repo root)
set -eu
CANOPY=${1:-build/canopy}
[ -x "$CANOPY" ] || { echo "readme_options.sh: no $CANOPY (build it first, or name the binary)" >&2; exit 1; }
python3 - "$CANOPY" README.md <<'PY'
import re, subprocess, sys
canopy, path = sys.argv[1], sys.argv[2]
text = open(path).read()
def table(m):
    out = subprocess.run([canopy, "help", "--markdown", m.group(1)], check=True, capture_output=True, text=True).stdout
    return m.group(0)[: m.end(1) - m.start(0)] + " -->\n" + out + "<!-- end of generated options -->"
new, n = re.subn(r"<!-- canopy help --markdown ([a-z]+) -->\n.*?<!-- end of generated options -->", table, text, flags=re.S)
open(path, "w").write(new)
print(f"{path}: {n} option tables written", file=sys.stderr)
PY
