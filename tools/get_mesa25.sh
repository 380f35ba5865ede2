#!/usr/bin/env bash
# get_mesa25.sh [DIR] -- unpack Mesa 25's lavapipe (Vulkan CPU driver) into DIR
# (default: <repo>/.mesa25) and print the environment that selects it.
#
# Why: CI checks the driver ray tracing path (VK_KHR_acceleration_structure,
# VK_KHR_ray_tracing_pipeline) on a CPU. Debian 12's own lavapipe (Mesa 22.3)
# lacks those extensions; bookworm-backports' mesa-vulkan-drivers (Mesa 25) has
# them. It is NEVER installed over the system Mesa: apt runs with a private
# source list and private state only to download the .debs (the backports
# driver plus whatever the installed system does not satisfy, e.g. a newer
# libdrm), which are then `dpkg -x`-ed into DIR. Nothing outside DIR changes.
#
# Use:  eval "$(tools/get_mesa25.sh)"   (it prints only the export lines)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
DIR=$(mkdir -p "${1:-$ROOT/.mesa25}" && cd "${1:-$ROOT/.mesa25}" && pwd)
LIB=$DIR/usr/lib/x86_64-linux-gnu
LVP=$LIB/libvulkan_lvp.so
die() { echo "get_mesa25: $*" >&2; exit 1; }

print_env() {
  echo "export VK_DRIVER_FILES=$DIR/lvp_icd.json"
  echo "export VK_ICD_FILENAMES=$DIR/lvp_icd.json"   # older loaders' name for it
  echo "export LD_LIBRARY_PATH=$LIB\${LD_LIBRARY_PATH:+:\$LD_LIBRARY_PATH}"
}

# Second call: the folder already holds a driver whose libraries all resolve.
if grep -qs "\"$LVP\"" "$DIR/lvp_icd.json" && [ -f "$LVP" ] &&
   ! LD_LIBRARY_PATH=$LIB ldd "$LVP" | grep -q 'not found'; then
  print_env; exit 0
fi

# Reuse this machine's Debian mirror (deb.debian.org when none is found).
MIRROR=$(cat /etc/apt/sources.list /etc/apt/sources.list.d/*.list \
  /etc/apt/sources.list.d/*.sources 2>/dev/null | grep -v '^ *#' |
  grep -oE 'https?://[^ ]+/debian/?( |$)' | head -n1 | tr -d ' ' || true)
MIRROR=${MIRROR:-http://deb.debian.org/debian}; MIRROR=${MIRROR%/}

TMP=$(mktemp -d); trap 'rm -rf "$TMP"' EXIT
mkdir -p "$TMP/lists/partial" "$TMP/cache/archives/partial" "$TMP/debs"
KEY=/usr/share/keyrings/debian-archive-keyring.gpg
for s in bookworm bookworm-updates bookworm-backports; do
  echo "deb [signed-by=$KEY] $MIRROR $s main"
done > "$TMP/sources.list"
APT=(-o Dir::Etc::SourceList="$TMP/sources.list" -o Dir::Etc::SourceParts=/dev/null
     -o Dir::State::Lists="$TMP/lists" -o Dir::Cache="$TMP/cache"
     -o APT::Sandbox::User=root -qq)

apt-get "${APT[@]}" --error-on=any update >"$TMP/log" 2>&1 ||
  die "apt-get update ($MIRROR, bookworm + backports) failed: $(grep -m1 -E '^(E|W):' "$TMP/log")"
# What installing the backports driver would fetch on this system (simulated only).
PKGS=$(apt-get "${APT[@]}" -s install --no-install-recommends \
         mesa-vulkan-drivers/bookworm-backports 2>"$TMP/log" |
       awk '/^Inst /{for(i=3;i<=NF;i++) if($i ~ /^\(/){print $2"="substr($i,2); break}}') ||
  die "cannot resolve mesa-vulkan-drivers/bookworm-backports: $(head -n1 "$TMP/log")"
[ -n "$PKGS" ] || die "apt resolved no packages for mesa-vulkan-drivers/bookworm-backports"
(cd "$TMP/debs" && apt-get "${APT[@]}" download $PKGS) >"$TMP/log" 2>&1 ||
  die "download failed: $(grep -m1 -E '^(E|W):' "$TMP/log")"

for deb in "$TMP"/debs/*.deb; do dpkg -x "$deb" "$DIR"; done
ls "$TMP"/debs > "$DIR/debs.txt"
[ -f "$LVP" ] || die "no libvulkan_lvp.so in the unpacked packages"
MISSING=$(LD_LIBRARY_PATH=$LIB ldd "$LVP" | grep 'not found' || true)
[ -z "$MISSING" ] || die "unresolved libraries: $(echo $MISSING)"
# The packaged manifest points at /usr/lib/...; point it at the unpacked copy.
sed "s#\"library_path\": *\"[^\"]*\"#\"library_path\": \"$LVP\"#" \
  "$DIR"/usr/share/vulkan/icd.d/lvp_icd*.json > "$DIR/lvp_icd.json"
print_env
