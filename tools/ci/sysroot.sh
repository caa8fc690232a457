#!/usr/bin/env bash
# Unpacks the target libraries rbpf-slam links (zlib, LCM and glib) into a build-local sysroot for
# the cross toolchains: tools/ci/sysroot.sh armhf|arm64  ->  build-sysroot/ARCH/
#
# The .debs come from the host's own apt sources, through a private apt state
# (build-sysroot/.apt-ARCH) that knows only ARCH, and are unpacked with
# dpkg-deb -x. Nothing is installed on the host and dpkg's foreign
# architectures are left alone: a multiarch armhf libc next to the host's is
# what makes mixed-library binaries crash. The C/C++ runtime and libgomp come
# with the cross compiler (/usr/<triplet>); header-only libraries from the
# host. Safe to run again: an up-to-date sysroot is kept.
set -euo pipefail
cd "$(dirname "$0")/../.."
arch=${1:?usage: tools/ci/sysroot.sh armhf|arm64}
case "$arch" in
  armhf|arm64) ;;
  *) echo "tools/ci/sysroot.sh: unknown architecture '$arch' (armhf or arm64)" >&2; exit 2 ;;
esac
# zlib, and LCM with what its library needs at link and run time.
packages=(zlib1g zlib1g-dev liblcm1 liblcm-dev libglib2.0-0 libpcre2-8-0 libffi8 libmount1 libblkid1 libselinux1)
root=$PWD/build-sysroot/$arch
state=$PWD/build-sysroot/.apt-$arch
stamp=$root/.packages
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "${packages[*]}" ]; then
  echo "sysroot up to date: $root"
  exit 0
fi

mkdir -p "$state/lists/partial" "$state/cache/archives/partial" "$state/debs"
: > "$state/status"  # an empty dpkg status: apt sees nothing installed for ARCH
apt_opts=(-o "APT::Architecture=$arch" -o "APT::Architectures::=$arch"
          -o "Dir::State::Lists=$state/lists" -o "Dir::State::status=$state/status"
          -o "Dir::Cache=$state/cache" -o "Debug::NoLocking=1" -o "APT::Sandbox::User=root")
echo "sysroot $arch: fetching the package lists"
apt-get "${apt_opts[@]}" -qq update
(cd "$state/debs" && rm -f ./*.deb && apt-get "${apt_opts[@]}" -qq download "${packages[@]}")

rm -rf "$root"
mkdir -p "$root"
for deb in "$state"/debs/*.deb; do
  echo "  unpacking $(basename "$deb")"
  dpkg-deb -x "$deb" "$root"
done
# The -dev symlinks are absolute (libz.so -> /lib/<triplet>/libz.so.1...):
# point them inside the sysroot instead.
find "$root" -type l -lname '/*' | while read -r link; do
  ln -sfn --relative "$root$(readlink "$link")" "$link"
done
echo "${packages[*]}" > "$stamp"
echo "sysroot ready: $root"
