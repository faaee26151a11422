#!/usr/bin/env bash
# `make deb`: a Debian package of synil, built by CPack's DEB generator from the workspace that
# `make build` compiled (build/ws), so packaging reuses that build instead of compiling again.
# Prefix /opt/synil (ROS's own convention, /opt/ros/<distro>: a prefix of its own with a
# setup.bash). Depends: package.xml's run dependencies mapped to Debian packages
# (scripts/deb_depends.py) plus the shared-library packages dpkg-shlibdeps finds in the binaries.
# Version: package.xml's version + the commit count and hash (+dirty for uncommitted changes).
# Then lintian on the result: its full output, and a failure for any error or warning whose tag
# packaging/lintian-accepted does not list with its reason.
# Output: build/deb/synil_<version>_<arch>.deb; the path is the last line printed.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd -P)
ws="${SYNIL_WS:-$root/build/ws}"
prefix=${SYNIL_PREFIX:-/opt/synil}
out="$root/build/deb"
export PATH=/usr/bin:$PATH

field() { sed -n "s:.*<$1[^>]*>\([^<]*\)</$1>.*:\1:p" "$root/package.xml" | head -n 1; }
upstream=$(field version)
if hash=$(git -C "$root" rev-parse --short=12 HEAD 2>/dev/null); then
  count=$(git -C "$root" rev-list --count HEAD)
  version="$upstream+git$count.$hash"
  git -C "$root" diff --quiet HEAD -- . || version+=".dirty"
else
  version="$upstream"
fi
arch=$(dpkg --print-architecture)
depends=$("$root/scripts/deb_depends.py" --check)
recommends=$("$root/scripts/deb_depends.py" --field recommends)
maintainer="$(field maintainer) <$(sed -n 's:.*<maintainer email="\([^"]*\)".*:\1:p' "$root/package.xml")>"

echo "deb: synil $version ($arch), prefix $prefix"
# The workspace, configured for the package's prefix (catkin bakes it into setup.sh).
"$root/scripts/build_workspace.sh" -DCMAKE_INSTALL_PREFIX="$prefix"

rm -rf "$out"
mkdir -p "$out"
name="synil_${version}_$arch"
# /usr/share/doc/synil: copyright and a changelog entry for this version (packaging/).
mkdir -p "$out/doc"
stamp=$(git -C "$root" log -1 --format=%ct 2>/dev/null || date +%s)
printf 'synil (%s) unstable; urgency=medium\n\n  * Local build of synil commit %s (make deb).\n\n -- %s  %s\n' \
  "$version" "${hash:-unknown}" "$maintainer" "$(date -R -d "@$stamp")" > "$out/doc/changelog"
gzip -9n "$out/doc/changelog"
cmake -S "$root/packaging" -B "$out/doc/build" -DCHANGELOG="$out/doc/changelog.gz" \
  > "$out/doc/cmake.log" 2>&1 || { cat "$out/doc/cmake.log" >&2; exit 1; }
cat > "$out/CPackConfig.cmake" <<EOF
set(CPACK_GENERATOR "DEB")
set(CPACK_CMAKE_GENERATOR "Unix Makefiles")
set(CPACK_INSTALL_CMAKE_PROJECTS "$ws/build;Project;ALL;/;$out/doc/build;synil_deb_doc;ALL;/")
set(CPACK_PACKAGE_NAME "synil")
set(CPACK_PACKAGE_VERSION "$version")
set(CPACK_PACKAGE_FILE_NAME "$name")
set(CPACK_PACKAGE_DIRECTORY "$out")
set(CPACK_PACKAGING_INSTALL_PREFIX "$prefix")
set(CPACK_INSTALL_PREFIX "$prefix")
# DESTDIR staging with the configured prefix, as scripts/check_install.sh installs.
set(CPACK_SET_DESTDIR ON)
set(CPACK_STRIP_FILES ON)
set(CPACK_PACKAGE_CONTACT "$maintainer")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "$maintainer")
set(CPACK_DEBIAN_PACKAGE_VERSION "$version")
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE "$arch")
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_PRIORITY "optional")
set(CPACK_DEBIAN_PACKAGE_DEPENDS "$depends")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "$recommends")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS
  "$out/_CPack_Packages/Linux/DEB/$name$prefix/lib")
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS OFF)
set(CPACK_DEBIAN_COMPRESSION_TYPE "xz")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "demonstration quality from motor synergy, SSRR and IQL for ROS 1")
set(CPACK_PACKAGE_DESCRIPTION "SynIL for ROS 1: label-free demonstration quality from motor
synergy, a synergy-regressed reward model (SSRR) and Implicit Q-Learning from
mixed-quality teleoperation data. Installed under $prefix: source
$prefix/setup.bash, then rosrun/roslaunch synil.")
EOF
(cd "$out" && cpack --config "$out/CPackConfig.cmake") > "$out/cpack.log" 2>&1 || {
  tail -n 40 "$out/cpack.log" >&2
  echo "error: cpack failed (log: $out/cpack.log)" >&2
  exit 1
}
deb="$out/$name.deb"
[[ -f "$deb" ]] || { echo "error: cpack made no $deb" >&2; exit 1; }
dpkg-deb --info "$deb" | sed -n '/Package:/,$p'
echo "lintian $(lintian --version | awk '{print $2}'):"
lintian --info --display-info "$deb" > "$out/lintian.log" 2>&1 || true
cat "$out/lintian.log"
# Errors and warnings whose tag packaging/lintian-accepted does not list.
accepted=$(grep -v '^#' "$root/packaging/lintian-accepted" | sed '/^$/d')
unaccepted=$(grep -E '^[EW]: ' "$out/lintian.log" | awk '{print $3}' | sort -u |
  grep -vxF "$accepted" || true)
if [[ -n "$unaccepted" ]]; then
  echo "error: lintian tags not in packaging/lintian-accepted: $unaccepted" >&2
  exit 1
fi
echo "lintian: every error and warning is accepted in packaging/lintian-accepted"
echo "deb: $deb"
