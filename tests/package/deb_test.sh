#!/usr/bin/env bash
# The Debian package (cmake/FaciesPackage.cmake) as a user gets it: cpack -G DEB builds it from
# the build folder; its fields and files are checked (the CLI and its data, nothing else), apt
# must find every Depends satisfiable here (`apt-get install --simulate`), and the program
# unpacked into an empty folder (`dpkg -x`) must make the talking head with its own data:
# the source tree is hidden from it (a private mount namespace) and FACIES_DATA_DIR unset.
# Usage: deb_test.sh BUILD_DIR SOURCE_DIR (run by CTest, label package)
set -euo pipefail
build_dir=$1
source_dir=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
unset FACIES_DATA_DIR

# gzip here: the same package 5 MB larger than with its xz, in 3 CPU-seconds instead of 40.
cpack --config "$build_dir/CPackConfig.cmake" -G DEB -B "$work/out" \
  -D CPACK_DEBIAN_COMPRESSION_TYPE=gzip >"$work/cpack.log" 2>&1 || {
  cat "$work/cpack.log"
  exit 1
}
debs=("$work"/out/facies_*.deb)
[ ${#debs[@]} -eq 1 ] && [ -f "${debs[0]}" ] || { echo "expected one facies_*.deb"; ls "$work/out"; exit 1; }
deb=${debs[0]}
echo "$(basename "$deb"): $(du -h "$deb" | cut -f1)"

fail() { echo "deb_test: $*" >&2; exit 1; }
field() { dpkg-deb -f "$deb" "$1"; }
[ "$(field Package)" = facies ] || fail "Package is '$(field Package)'"
[ -n "$(field Version)" ] && [ -n "$(field Maintainer)" ] && [ -n "$(field Description)" ] ||
  fail "Version, Maintainer or Description is empty"
depends=$(field Depends)
echo "Depends: $depends"
# The package names, without versions or alternatives.
sed -e 's/, /\n/g' <<<"$depends" | sed -e 's/[ |].*//' >"$work/depends"
for needed in ffmpeg libegl1 libgl1 libegl-mesa0 libgl1-mesa-dri espeak-ng-data pocketsphinx-en-us libc6 \
    libstdc++6 libespeak-ng1 libepoxy0; do
  grep -qxF "$needed" "$work/depends" || fail "Depends lacks $needed"
done
dpkg-deb -c "$deb" | awk '{print $6}' >"$work/files"
for file in ./usr/bin/facies ./usr/share/facies/head.glb ./usr/share/facies/rigs/ict_default.json \
    ./usr/share/facies/ict-facekit/identity_modes.f32 ./usr/share/facies/LICENSE; do
  grep -qx "$file" "$work/files" || fail "the package lacks $file"
done
# The CLI and its data only: no headers, libraries, CMake package or Python package.
if grep -Ev '^\./usr/(bin/facies|share/facies(/.*)?|share/?|bin/?)?$|^\./$' "$work/files"; then
  fail "the package holds more than the CLI and its data (above)"
fi

# Every Depends resolvable by apt on this machine (what `apt-get install ./facies_*.deb` does).
apt-get install --simulate --no-install-recommends "$deb" >"$work/apt.log" 2>&1 || {
  cat "$work/apt.log"
  fail "apt-get cannot install the package"
}

dpkg -x "$deb" "$work/root"
run() {
  cd "$work"
  local facies=$work/root/usr/bin/facies
  "$facies" --version
  for output in hello.mp4 hello.tsv; do
    "$facies" say "Hello there." -o "$work/$output" >"$work/say.log" 2>&1 || {
      cat "$work/say.log"
      return 1
    }
  done
}
# Hide the source tree (and with it data/ and the build folder) where a mount namespace can be
# made: as root, or as a user where unprivileged user namespaces are allowed.
hide=()
if unshare -m true 2>/dev/null; then
  hide=(unshare -m)
elif unshare -rm true 2>/dev/null; then
  hide=(unshare -rm)
fi
if [ ${#hide[@]} -gt 0 ]; then
  export -f run
  export work source_dir
  "${hide[@]}" bash -euo pipefail -c \
    'mount --make-rprivate / && mount -t tmpfs tmpfs "$source_dir" && [ ! -e "$source_dir/data" ] && run'
else
  echo "deb_test: no mount namespace here; the source tree stays visible to the program"
  run
fi

probe=$(ffprobe -v error -show_entries stream=codec_type,codec_name:format=duration -of csv=p=0 \
  "$work/hello.mp4")
echo "hello.mp4: $(tr '\n' ' ' <<<"$probe")"
grep -q "^h264,video" <<<"$probe" || fail "hello.mp4 has no H.264 video stream"
grep -q ",audio" <<<"$probe" || fail "hello.mp4 has no audio stream"
duration=$(tail -n 1 <<<"$probe")
awk -v d="$duration" 'BEGIN { exit !(d > 0.5 && d < 10) }' || fail "hello.mp4 lasts $duration s"
[ "$(wc -l <"$work/hello.tsv")" -ge 3 ] || fail "hello.tsv has fewer than 3 mouth cues"
echo "deb_test: the package installs and its facies says hello"
