#!/usr/bin/env bash
# Local stand-ins for the base images the Dockerfile's FROM lines name, for a
# machine that reaches Debian's mirrors but no container registry. Each one is
# tagged with exactly the name the Dockerfile uses (docker.io/library/...):
#   debian:bookworm-slim    Debian 12 from Debian's packages (mmdebstrap, minbase)
#   rust:<X.Y>-bookworm     that base + build-essential, git, curl,
#                           pkg-config (apt) + this machine's Rust
#                           toolchain under /usr/local (the official image's
#                           layout: CARGO_HOME=/usr/local/cargo, RUSTUP_HOME=/usr/local/rustup)
#   node:<N>-bookworm-slim  that base + this machine's Node.js and npm under
#                           /usr/local (the official image's layout)
# A stand-in that exists is reused (delete it with `buildah rmi NAME` to remake
# it). The Rust and Node versions the FROM lines name must be the ones here.
# Usage: standins.sh [Dockerfile]      (as root; buildah and mmdebstrap)
set -euo pipefail

DOCKERFILE=${1:-Dockerfile}
SUITE=bookworm

log() { printf '== standins: %s\n' "$*"; }

have_image() { buildah inspect --type image "$1" >/dev/null 2>&1; }

# The names of the FROM lines that are images (not earlier stages).
from_images() {
  awk 'toupper($1) == "FROM" {
         img = ""; as = "";
         for (i = 2; i <= NF; i++) {
           if ($i ~ /^--/) continue;
           if (img == "") { img = $i; continue }
           if (toupper($i) == "AS" && i < NF) { as = $(i + 1); break }
         }
         if (!(img in stages)) print img;
         if (as != "") stages[as] = 1
       }' "$1" | sort -u
}

# docker.io/library/NAME:TAG for an official image's short name.
qualified() {
  case "$1" in
    */*) echo "$1" ;;
    *) echo "docker.io/library/$1" ;;
  esac
}

make_debian() {
  local name=$1 tmp ctr mnt
  log "$name: mmdebstrap --variant=minbase $SUITE"
  tmp=$(mktemp -d /var/tmp/aerobat-standin.XXXXXX)
  # The official slim images leave out documentation, manuals and
  # translations (dpkg path-exclude, kept for later apt-get installs too).
  mmdebstrap --quiet --variant=minbase --format=tar \
    --dpkgopt='path-exclude=/usr/share/doc/*' --dpkgopt='path-include=/usr/share/doc/*/copyright' \
    --dpkgopt='path-exclude=/usr/share/man/*' --dpkgopt='path-exclude=/usr/share/info/*' \
    --dpkgopt='path-exclude=/usr/share/groff/*' --dpkgopt='path-exclude=/usr/share/lintian/*' \
    --dpkgopt='path-exclude=/usr/share/locale/*' \
    "$SUITE" "$tmp/rootfs.tar" \
    http://deb.debian.org/debian \
    "deb http://deb.debian.org/debian $SUITE-updates main" \
    "deb http://deb.debian.org/debian-security $SUITE-security main"
  ctr=$(buildah from scratch)
  mnt=$(buildah mount "$ctr")
  tar -C "$mnt" -xf "$tmp/rootfs.tar"
  # The certificate authorities this machine adds to Debian's (its network
  # may pass through a TLS proxy) are trusted in the stand-ins too: copied
  # where update-ca-certificates finds them, and the host's bundle until
  # the ca-certificates package is installed.
  if [ -d /usr/local/share/ca-certificates ] && [ -f /etc/ssl/certs/ca-certificates.crt ]; then
    mkdir -p "$mnt/usr/local/share/ca-certificates" "$mnt/etc/ssl/certs"
    cp -a /usr/local/share/ca-certificates/. "$mnt/usr/local/share/ca-certificates/"
    cp /etc/ssl/certs/ca-certificates.crt "$mnt/etc/ssl/certs/ca-certificates.crt"
  fi
  # As in the official image: no package lists left behind.
  rm -rf "$mnt"/var/lib/apt/lists/* "$mnt"/var/cache/apt/*.bin
  buildah umount "$ctr" >/dev/null
  rm -rf "$tmp"
  buildah config --cmd '["bash"]' \
    --env PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    --label org.aerobat.standin="debian $SUITE minbase (mmdebstrap)" "$ctr"
  buildah commit --quiet --rm "$ctr" "$name" >/dev/null
}

# apt-get install inside a working container.
apt_in() {
  local ctr=$1
  shift
  buildah run --isolation chroot "$ctr" -- sh -c \
    "apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $* >/dev/null && rm -rf /var/lib/apt/lists/*"
}

make_rust() {
  local name=$1 base=$2 want have sysroot tc ctr mnt b
  want=${name##*:}
  want=${want%%-*}
  have=$(rustc --version | awk '{print $2}')
  case "$have" in
    "$want" | "$want".*) ;;
    *) echo "standins: $name names Rust $want, this machine has rustc $have" >&2; return 1 ;;
  esac
  log "$name: $base + build tools (apt) + rustc $have from $(rustc --print sysroot)"
  sysroot=$(rustc --print sysroot)
  tc="$have-x86_64-unknown-linux-gnu"
  ctr=$(buildah from "$base")
  apt_in "$ctr" ca-certificates curl git build-essential pkg-config
  mnt=$(buildah mount "$ctr")
  mkdir -p "$mnt/usr/local/rustup/toolchains/$tc" "$mnt/usr/local/cargo/bin"
  # The toolchain without its documentation and sources (the official image's
  # minimal profile has neither).
  tar -C "$sysroot" --exclude=./share/doc --exclude=./lib/rustlib/src -cf - . |
    tar -C "$mnt/usr/local/rustup/toolchains/$tc" -xf -
  for b in "$mnt/usr/local/rustup/toolchains/$tc"/bin/*; do
    ln -s "/usr/local/rustup/toolchains/$tc/bin/$(basename "$b")" "$mnt/usr/local/cargo/bin/$(basename "$b")"
  done
  buildah umount "$ctr" >/dev/null
  buildah config \
    --env RUSTUP_HOME=/usr/local/rustup --env CARGO_HOME=/usr/local/cargo \
    --env PATH=/usr/local/cargo/bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    --env RUST_VERSION="$have" \
    --label org.aerobat.standin="$base + rustc $have" "$ctr"
  buildah commit --quiet --rm "$ctr" "$name" >/dev/null
}

make_node() {
  local name=$1 base=$2 want have ctr mnt
  want=${name##*:}
  want=${want%%-*}
  have=$(node --version)
  have=${have#v}
  case "$have" in
    "$want" | "$want".*) ;;
    *) echo "standins: $name names Node $want, this machine has node $have" >&2; return 1 ;;
  esac
  log "$name: $base + node $have and npm $(npm --version) from $(command -v node)"
  ctr=$(buildah from "$base")
  mnt=$(buildah mount "$ctr")
  mkdir -p "$mnt/usr/local/bin" "$mnt/usr/local/lib/node_modules"
  cp "$(readlink -f "$(command -v node)")" "$mnt/usr/local/bin/node"
  cp -a "$(readlink -f "$(dirname "$(readlink -f "$(command -v npm)")")/..")" "$mnt/usr/local/lib/node_modules/npm"
  ln -s ../lib/node_modules/npm/bin/npm-cli.js "$mnt/usr/local/bin/npm"
  ln -s ../lib/node_modules/npm/bin/npx-cli.js "$mnt/usr/local/bin/npx"
  # Node's own roots plus the base's bundle (as the host's npm trusts them).
  [ ! -f "$mnt/etc/ssl/certs/ca-certificates.crt" ] ||
    buildah config --env NODE_EXTRA_CA_CERTS=/etc/ssl/certs/ca-certificates.crt "$ctr"
  buildah umount "$ctr" >/dev/null
  buildah config --env NODE_VERSION="$have" --cmd '["node"]' \
    --label org.aerobat.standin="$base + node $have" "$ctr"
  buildah commit --quiet --rm "$ctr" "$name" >/dev/null
}

main() {
  [ "$(id -u)" = 0 ] || { echo "standins: run as root (buildah)" >&2; return 1; }
  local base img name
  base=$(qualified "debian:$SUITE-slim")
  have_image "$base" || make_debian "$base"
  for img in $(from_images "$DOCKERFILE"); do
    name=$(qualified "$img")
    if have_image "$name"; then
      log "$name: present"
      continue
    fi
    case "$img" in
      debian:"$SUITE"-slim) ;;
      rust:*-"$SUITE") make_rust "$name" "$base" ;;
      node:*-"$SUITE"-slim) make_node "$name" "$base" ;;
      *) echo "standins: no recipe for the base image $img" >&2; return 1 ;;
    esac
  done
}

main
