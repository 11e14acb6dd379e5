#!/usr/bin/env bash
# What the firmware tests need: the AVR toolchain, Debian's Arduino core and simavr (ATmega328P
# emulator, with headers). Installs whatever is missing with apt when run as root; elsewhere it
# names the packages and leaves the tests to skip. With SACNAV_REQUIRE_AVR=1 (CI) a failed or
# impossible install is an error instead.
set -uo pipefail
PACKAGES=(gcc-avr avr-libc arduino-core-avr simavr libsimavr-dev libelf-dev pkg-config gcc)

missing=()
for package in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
[ ${#missing[@]} -eq 0 ] && exit 0

fail() {
    if [ "${SACNAV_REQUIRE_AVR:-0}" = 1 ]; then
        echo "hardware-tools: $1; SACNAV_REQUIRE_AVR=1 says the firmware tests must run" >&2
        exit 1
    fi
    echo "hardware-tools: $1; the AVR firmware tests will skip" >&2
    exit 0
}

if [ "$(id -u)" -ne 0 ] || ! command -v apt-get >/dev/null; then
    fail "missing ${missing[*]} (install them as root: apt-get install ${missing[*]})"
fi
echo "hardware-tools: installing ${missing[*]}"
start=$(date +%s)
export DEBIAN_FRONTEND=noninteractive
apt-get -o DPkg::Lock::Timeout=300 update -qq || fail "apt-get update failed"
apt-get -o DPkg::Lock::Timeout=300 install -y -qq --no-install-recommends "${missing[@]}" >/dev/null \
    || fail "apt-get install ${missing[*]} failed"
echo "hardware-tools: installed in $(( $(date +%s) - start )) s"
