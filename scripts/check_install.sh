#!/usr/bin/env bash
# The install space on its own. Installs the built workspace (build/ws) for the prefix
# /opt/synil into a fresh staging directory (DESTDIR), or, with --deb FILE, unpacks a .deb made
# by `make deb` instead; then checks the staged files: no symbolic link, no file naming the
# checkout or the build tree, no RPATH/RUNPATH into them. Then, in a mount namespace where the
# checkout and the build tree are empty tmpfs mounts and the staged files sit at /opt/synil, it
# runs scripts/installed_checks.sh: rospack, every launch file, the nodelets, rosrun, the tiny
# arm pipeline and (not with --deb) the tiny D4RL pipeline from the installed tools. Needs root
# (unshare --mount).
# Last line: "N passed, N failed" (one check each).
set -uo pipefail
usage() {
  echo "usage: scripts/check_install.sh [--deb FILE.deb]"
  echo "  without --deb: install build/ws (configured for ${SYNIL_PREFIX:-/opt/synil}) into a"
  echo "  scratch DESTDIR and check it; with --deb: check the files of that package instead"
}
deb=""
case "${1:-}" in
  --deb) deb=${2:?--deb needs a .deb file} ;;
  -h | --help) usage; exit 0 ;;
  "") ;;
  *) usage >&2; exit 2 ;;
esac
root=$(cd "$(dirname "$0")/.." && pwd -P)
ws=$(mkdir -p "${SYNIL_WS:-$root/build/ws}" && cd "${SYNIL_WS:-$root/build/ws}" && pwd -P)
prefix=${SYNIL_PREFIX:-/opt/synil}
export PATH=/usr/bin:$PATH
passed=0
failed=0
tmp=$(mktemp -d /tmp/synil_install_check_XXXXXX)
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=install_check_lib.sh
source "$root/scripts/install_check_lib.sh"
give_up() {
  echo "error: $1"
  echo "$passed passed, $((failed + 1)) failed"
  exit 1
}

staged="$tmp/root"
mkdir -p "$staged"
if [[ -n "$deb" ]]; then
  deb=$(readlink -f "$deb")
  dpkg-deb -x "$deb" "$staged" || give_up "dpkg-deb -x $deb failed"
  echo "install check: the files of $(basename "$deb")"
else
  # The workspace as built, configured for the prefix, installed into a scratch root.
  "$root/scripts/build_workspace.sh" -DCMAKE_INSTALL_PREFIX="$prefix" > "$tmp/build.log" 2>&1 ||
    { tail -n 40 "$tmp/build.log"; give_up "build for prefix $prefix failed"; }
  make -C "$ws/build" install DESTDIR="$staged" > "$tmp/install.log" 2>&1 ||
    { tail -n 40 "$tmp/install.log"; give_up "make install DESTDIR=$staged failed"; }
fi
[[ -d "$staged$prefix" ]] || give_up "nothing installed under $prefix"

# The files themselves: real files only, no path into the checkout or the build tree.
no_symlinks() { [[ -z "$(find "$staged" -type l | tee /dev/stderr)" ]]; }
check no_symlinks no_symlinks
no_tree_paths() { ! grep -rlF -e "$root/" -e "$ws/" "$staged"; }
check no_checkout_paths no_tree_paths
no_tree_rpath() {
  local file bad=0
  while IFS= read -r -d '' file; do
    [[ "$(head -c 4 "$file")" == $'\x7fELF' ]] || continue
    if readelf -d "$file" | grep -E 'R(UN)?PATH' | grep -F -e "$root" -e "$ws"; then
      echo "$file"
      bad=1
    fi
  done < <(find "$staged" -type f -print0)
  [[ $bad -eq 0 ]]
}
check no_build_rpath no_tree_rpath

# The rest in a mount namespace in which the checkout and the build tree are hidden.
if ! unshare --mount --propagation private true 2> "$tmp/unshare.log"; then
  cat "$tmp/unshare.log"
  give_up "unshare --mount failed: hiding the source tree needs root and util-linux's unshare"
fi
cp "$root/scripts/installed_checks.sh" "$root/scripts/install_check_lib.sh" \
  "$root/test/data/tiny_pipeline.yaml" \
  "$root/test/data/tiny_d4rl.yaml" "$tmp/"
mv "$tmp/tiny_pipeline.yaml" "$tmp/tiny.yaml"
hide="$root"
[[ "$ws" == "$root"/* ]] || hide+=":$ws"
# The package's files are the install space's (same build, same install rules): its check leaves
# out the D4RL pipeline, which the install-space check runs, to keep CI short.
SYNIL_CHECK_D4RL=$([[ -n "$deb" ]] && echo 0 || echo 1) \
  SYNIL_STAGE="$staged$prefix" SYNIL_PREFIX="$prefix" SYNIL_HIDE="$hide" SYNIL_CHECK_TMP="$tmp" \
  SYNIL_LAUNCH_COUNT=$(find "$root/launch" -maxdepth 1 -name '*.launch' | wc -l) \
  unshare --mount --propagation private bash "$tmp/installed_checks.sh" 2>&1 | tee "$tmp/inside.log"
read -r p f < <(grep -E '^[0-9]+ passed, [0-9]+ failed' "$tmp/inside.log" | tail -n 1 |
  awk '{print $1, $3}')
passed=$((passed + ${p:-0}))
failed=$((failed + ${f:-1}))
# The inner script printed its own count above; this total is the last line.
echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
