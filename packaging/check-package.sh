#!/usr/bin/env bash
# Builds the Debian package and the tarball of a built tree with cpack, then checks them:
#  - each holds the two programs, every preset, the desktop file, the icon and the metainfo, and
#    nothing else;
#  - the .deb's name, version and owner, and its Depends naming the package of every library the
#    programs link (and the Qt platform plugins);
#  - the desktop file passes desktop-file-validate, the metainfo appstreamcli validate, the icon
#    is well-formed SVG;
#  - the programs unpacked from the .deb (and the tarball) print the project version without a
#    display, and find the installed presets: HBAC_PRESETS unset, started through PATH from a
#    folder outside the source tree.
# usage: packaging/check-package.sh BUILD_DIR [OUT_DIR]      (OUT_DIR defaults to
#        BUILD_DIR/package-check; it is emptied first)
# Exit status: 0 when every check passes, 1 when one fails (each failure is named on stderr),
# 2 on bad usage.
set -euo pipefail

if (($# < 1 || $# > 2)); then
  echo "usage: $0 BUILD_DIR [OUT_DIR]" >&2
  exit 2
fi
build=$(cd "$1" && pwd -P)
out=${2:-$build/package-check}
cache=$build/CMakeCache.txt
if [[ ! -f $cache || ! -f $build/CPackConfig.cmake ]]; then
  echo "check-package: $build is not a configured build tree (no CMakeCache.txt, CPackConfig.cmake)" >&2
  exit 1
fi
cache_value() { sed -n "s/^$1:[A-Z]*=//p" "$cache" | head -n 1; }
version=$(cache_value CMAKE_PROJECT_VERSION)
source_dir=$(cache_value hbac-workbench_SOURCE_DIR)
cpack=$(dirname "$(cache_value CMAKE_COMMAND)")/cpack
app_id=org.hbacworkbench.HbacWorkbench

failures=0
fail() {
  echo "check-package: FAIL: $*" >&2
  failures=$((failures + 1))
}
ok() { echo "check-package: ok: $*"; }

for tool in "$cpack" dpkg dpkg-deb readelf ldd tar desktop-file-validate appstreamcli xmllint; do
  command -v "$tool" >/dev/null || fail "$tool is not installed (packaging/bootstrap.sh installs it)"
done
[[ -n $version && -d $source_dir/presets ]] || fail "no project version or presets folder in $cache"
((failures == 0)) || exit 1

# --- build both packages into a folder of this check's own ------------------------------------
rm -rf "$out"
mkdir -p "$out"
out=$(cd "$out" && pwd -P)
if ! "$cpack" --config "$build/CPackConfig.cmake" -G "DEB;TGZ" -B "$out" >"$out/cpack.log" 2>&1; then
  cat "$out/cpack.log" >&2
  echo "check-package: FAIL: cpack" >&2
  exit 1
fi
arch=$(dpkg --print-architecture)
deb=$out/hbac-workbench_${version}_${arch}.deb
tgz=$out/hbac-workbench-${version}-Linux.tar.gz
for f in "$deb" "$tgz"; do
  [[ -s $f ]] || { cat "$out/cpack.log" >&2; fail "cpack made no ${f##*/}"; }
done
((failures == 0)) || exit 1
ok "cpack: ${deb##*/} ($(stat -c %s "$deb") bytes), ${tgz##*/} ($(stat -c %s "$tgz") bytes)"

# --- contents: exactly the expected files, relative to the prefix -------------------------------
expected=(bin/hbac bin/hbac-cli
          share/hbac-workbench/slurm-sweep.sh share/hbac-workbench/parallel-sweep.sh
          "share/applications/$app_id.desktop"
          "share/icons/hicolor/scalable/apps/$app_id.svg"
          "share/metainfo/$app_id.metainfo.xml")
presets=0
while IFS= read -r -d '' f; do
  expected+=("share/hbac-workbench/presets/${f#"$source_dir/presets/"}")
  presets=$((presets + 1))
done < <(find "$source_dir/presets" -type f -print0)
((presets > 0)) || fail "no presets in $source_dir/presets"
printf '%s\n' "${expected[@]}" | LC_ALL=C sort >"$out/expected.txt"

# compare_contents WHAT LISTING: LISTING holds one packaged file per line, relative to the prefix.
compare_contents() {
  local what=$1 listing=$2 missing extra
  LC_ALL=C sort -o "$listing" "$listing"
  missing=$(LC_ALL=C comm -23 "$out/expected.txt" "$listing")
  extra=$(LC_ALL=C comm -13 "$out/expected.txt" "$listing")
  [[ -z $missing ]] || fail "$what lacks: $(tr '\n' ' ' <<<"$missing")"
  [[ -z $extra ]] || fail "$what holds files nobody expects (add them to packaging/check-package.sh if they belong): $(tr '\n' ' ' <<<"$extra")"
  [[ -n $missing$extra ]] || ok "$what holds the ${#expected[@]} expected files ($presets presets)"
}

dpkg-deb -c "$deb" >"$out/deb-contents.txt"
# Lines: mode owner/group size date time ./path
awk '$1 !~ /^d/ {print $6}' "$out/deb-contents.txt" | grep -v '^\./usr/' >"$out/deb-outside-usr.txt" || true
[[ ! -s $out/deb-outside-usr.txt ]] || fail ".deb installs outside /usr: $(cat "$out/deb-outside-usr.txt")"
awk '$1 !~ /^d/ {print $6}' "$out/deb-contents.txt" | sed -n 's|^\./usr/||p' >"$out/deb-files.txt"
compare_contents ".deb" "$out/deb-files.txt"
awk '$2 != "root/root" {print $6}' "$out/deb-contents.txt" >"$out/deb-not-root.txt"
[[ ! -s $out/deb-not-root.txt ]] || fail ".deb has entries not owned by root: $(cat "$out/deb-not-root.txt")"
for exe in hbac hbac-cli; do
  mode=$(awk -v p="./usr/bin/$exe" '$6 == p {print $1}' "$out/deb-contents.txt")
  [[ $mode == -rwxr-xr-x ]] || fail ".deb: usr/bin/$exe has mode '$mode', not -rwxr-xr-x"
done

top=hbac-workbench-${version}-Linux
tar -tzf "$tgz" | grep -v '/$' >"$out/tgz-listing.txt"
grep -v "^$top/" "$out/tgz-listing.txt" >"$out/tgz-outside.txt" || true
[[ ! -s $out/tgz-outside.txt ]] || fail "tarball has files outside $top/: $(cat "$out/tgz-outside.txt")"
sed -n "s|^$top/||p" "$out/tgz-listing.txt" >"$out/tgz-files.txt"
compare_contents "tarball" "$out/tgz-files.txt"

# --- control fields and dependencies -------------------------------------------------------------
for kv in "Package=hbac-workbench" "Version=$version" "Architecture=$arch"; do
  got=$(dpkg-deb -f "$deb" "${kv%%=*}")
  [[ $got == "${kv#*=}" ]] || fail ".deb ${kv%%=*} is '$got', expected '${kv#*=}'"
done
depends=$(dpkg-deb -f "$deb" Depends)
[[ -n $depends ]] || fail ".deb declares no Depends"
declared=" $(tr ',|' '\n\n' <<<"$depends" | sed 's/(.*//; s/[[:space:]]//g' | tr '\n' ' ') "

staging=$out/staging
mkdir -p "$staging"
dpkg-deb -x "$deb" "$staging"

# The package that owns an installed file (Debian 12 merges /lib into /usr/lib; dpkg knows one).
owner_of() {
  local p=$1 c r
  for c in "$p" "/usr$p" "${p#/usr}" "$(readlink -f "$p")"; do
    [[ $c == /* ]] || continue
    r=$(dpkg -S "$c" 2>/dev/null) || continue
    r=$(sed -n '/^diversion/!{s/[:,].*//p;q}' <<<"$r")
    [[ -n $r ]] && echo "$r" && return 0
  done
  return 1
}
mark=$failures
declare -A checked=()
for exe in hbac hbac-cli; do
  bin=$staging/usr/bin/$exe
  ldd_out=$(ldd "$bin" 2>&1) || { fail "ldd $exe: $ldd_out"; continue; }
  while read -r lib; do
    [[ -z ${checked[$lib]:-} ]] || continue
    checked[$lib]=1
    path=$(awk -v l="$lib" '$1 == l && $2 == "=>" {print $3}' <<<"$ldd_out")
    if [[ -z $path || ! -e $path ]]; then
      fail "$exe links $lib, which is not found"
      continue
    fi
    if ! pkg=$(owner_of "$path"); then
      fail "$exe links $path, which no Debian package provides"
      continue
    fi
    [[ $declared == *" $pkg "* ]] || fail "$exe links $lib from $pkg, which the .deb's Depends lacks"
  done < <(readelf -d "$bin" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
done
((${#checked[@]} > 0)) || fail "found no linked libraries in the programs"
[[ $declared == *" qt6-qpa-plugins "* ]] || fail ".deb's Depends lacks qt6-qpa-plugins (the window's platform plugins)"
((failures > mark)) || ok "Depends name every linked library's package: $depends"

# --- desktop file, metainfo, icon ---------------------------------------------------------------
share=$staging/usr/share
desktop=$share/applications/$app_id.desktop
metainfo=$share/metainfo/$app_id.metainfo.xml
icon=$share/icons/hicolor/scalable/apps/$app_id.svg
if [[ -f $desktop ]]; then
  if ! report=$(desktop-file-validate "$desktop" 2>&1) || grep -Eq '(error|warning):' <<<"$report"; then
    fail "desktop-file-validate: $report"
  else
    ok "desktop-file-validate${report:+ (hints: $report)}"
  fi
  exec_name=$(sed -n 's/^Exec=\([^ ]*\).*/\1/p' "$desktop")
  [[ $exec_name == hbac && -x $staging/usr/bin/$exec_name ]] || fail "desktop file runs '$exec_name', not the packaged hbac"
  [[ $(sed -n 's/^Icon=//p' "$desktop") == "$app_id" ]] || fail "desktop file's Icon is not $app_id"
fi
if [[ -f $metainfo ]]; then
  if ! report=$(cd "$out" && appstreamcli validate --no-net "$metainfo" 2>&1); then
    fail "appstreamcli validate: $report"
  else
    ok "appstreamcli validate: $(tail -n 1 <<<"$report")"
  fi
  # The installed tree as a whole: the metainfo with the desktop file it launches.
  report=$(cd "$out" && appstreamcli validate-tree --no-net "$staging" 2>&1) \
    || fail "appstreamcli validate-tree: $report"
  release=$(xmllint --xpath 'string(/component/releases/release[1]/@version)' "$metainfo" 2>/dev/null || true)
  [[ $release == "$version" ]] || fail "metainfo's newest release is '$release', the project is $version (add a <release>)"
  launchable=$(xmllint --xpath 'string(/component/launchable[@type="desktop-id"])' "$metainfo" 2>/dev/null || true)
  [[ $launchable == "$app_id.desktop" ]] || fail "metainfo launches '$launchable', not $app_id.desktop"
  [[ $(xmllint --xpath 'string(/component/id)' "$metainfo" 2>/dev/null || true) == "$app_id" ]] \
    || fail "metainfo's id is not $app_id"
fi
if [[ -f $icon ]]; then
  if ! report=$(xmllint --noout "$icon" 2>&1); then
    fail "icon is not well-formed XML: $report"
  elif [[ $(xmllint --xpath 'concat(local-name(/*), " ", namespace-uri(/*), " ", /*/@viewBox)' "$icon") \
          != "svg http://www.w3.org/2000/svg "?* ]]; then
    fail "icon is not an SVG with a viewBox"
  else
    ok "icon is SVG"
  fi
fi

# --- the programs, run from the unpacked packages ------------------------------------------------
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
case $work/ in "$source_dir"/*) fail "temporary folder $work is inside the source tree" ;; esac
# No display, no preset override, a working folder outside the source tree.
run() { (cd "$work" && env -u HBAC_PRESETS -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM "$@"); }

tar -xzf "$tgz" -C "$out"
mark=$failures
for prefix in "$staging/usr" "$out/$top"; do
  for exe in hbac-cli hbac; do
    got=$(run "$prefix/bin/$exe" --version 2>&1) || fail "$prefix/bin/$exe --version failed: $got"
    [[ $got == "$exe $version" ]] || fail "$prefix/bin/$exe --version printed '$got', expected '$exe $version'"
  done
done
((failures > mark)) || ok "hbac --version and hbac-cli --version print $version (.deb and tarball)"

presets_dir=$staging/usr/share/hbac-workbench/presets
mark=$failures
row="| Table 2: two-level Indirect (ERL) | 10 |"
if got=$(run env PATH="$staging/usr/bin:$PATH" hbac-cli reproduce --table 2 --jobs 2 2>&1) \
    && [[ $got == *"$row"* ]]; then
  ok "hbac-cli reproduce --table 2 runs from the .deb, started through PATH"
else
  fail "hbac-cli reproduce --table 2 from the .deb: $got"
fi
# The CLI names no folder when it succeeds; without the installed preset it must name where it looked.
preset=table2-indirect-erl.json
if [[ ! -f $presets_dir/$preset ]]; then
  fail "the .deb has no $preset to run"
else
  mv "$presets_dir/$preset" "$out/$preset"
  if got=$(run env PATH="$staging/usr/bin:$PATH" hbac-cli reproduce --table 2 --jobs 2 2>&1); then
    fail "hbac-cli reproduce succeeded without the installed $preset: it reads presets elsewhere"
  elif [[ $got != *"$presets_dir/$preset"* ]]; then
    fail "hbac-cli does not look for presets in $presets_dir: $got"
  fi
  mv "$out/$preset" "$presets_dir/$preset"
fi

# The installed sweep script takes hbac-cli from PATH and a bundled preset by name.
mark=$failures
if got=$(run env PATH="$staging/usr/bin:$PATH" "$staging/usr/share/hbac-workbench/parallel-sweep.sh" 2 \
           table1-case6-direct-17hz 1-4 2>&1) && [[ $got == *'"successes"'* ]]; then
  ok "the installed parallel-sweep.sh runs the installed hbac-cli from PATH"
else
  fail "the installed parallel-sweep.sh: $got"
fi

for prefix in "$staging/usr" "$out/$top"; do
  # Without a display, hbac runs the preset headless and names the file it ran.
  if ! got=$(run env PATH="$prefix/bin:$PATH" hbac --preset table2-indirect-erl --seed 1 2>&1 >"$work/result.json"); then
    fail "hbac --preset from $prefix: $got"
  elif [[ $got != *"ran $prefix/share/hbac-workbench/presets/table2-indirect-erl.json headless"* ]]; then
    fail "hbac from $prefix did not run the installed preset: $got"
  elif ! grep -q '"preset"' "$work/result.json"; then
    fail "hbac from $prefix printed no result: $(head -c 300 "$work/result.json")"
  fi
done
((failures > mark)) || ok "hbac and hbac-cli find the installed presets (.deb and tarball)"

if ((failures == 0)); then
  echo "check-package: all checks passed"
  exit 0
fi
echo "check-package: $failures checks failed (files in $out)" >&2
exit 1
