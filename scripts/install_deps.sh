#!/usr/bin/env bash
# Installs, with apt-get, whatever the build and the test suite need and this machine lacks.
# Debian 12 (bookworm) package names. Safe to run again: it installs only what is missing.
set -euo pipefail
packages=(build-essential cmake pkg-config clang-format libtinygltf-dev libdraco-dev draco libgtest-dev
          nlohmann-json3-dev libstb-dev libmeshoptimizer-dev clang libclang-rt-14-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}" >&2
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${missing[@]}" >/dev/null
fi

# Node.js runs the glTF-Validator; Debian's packages when the machine has no node of its own.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  echo "installing: nodejs npm" >&2
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq nodejs npm >/dev/null
fi
# The Khronos glTF-Validator, from the npm registry, into the repo's .tools/ (not system-wide).
tools="$(cd "$(dirname "$0")/.." && pwd)/.tools"
if [ ! -f "$tools/node_modules/gltf-validator/package.json" ]; then
  echo "installing: gltf-validator (npm) into $tools" >&2
  mkdir -p "$tools"
  npm install --prefix "$tools" --no-audit --no-fund --silent gltf-validator@2.0.0-dev.3.10 >/dev/null
fi

# == web (web/README.md): Debian's Emscripten (the WebAssembly decoder), Chromium (the headless
# render test), brotli (the size figure); the npm packages of web/package-lock.json (three,
# puppeteer-core without a browser download, glTF-Transform) into web/node_modules.
root="$(cd "$(dirname "$0")/.." && pwd)"
web_missing=()
for p in emscripten chromium brotli; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || web_missing+=("$p")
done
if [ ${#web_missing[@]} -gt 0 ]; then
  echo "installing: ${web_missing[*]}" >&2
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${web_missing[@]}" >/dev/null
fi
if [ ! -f "$root/web/node_modules/.package-lock.json" ] || [ "$root/web/package-lock.json" -nt "$root/web/node_modules/.package-lock.json" ]; then
  echo "installing: web/package-lock.json's npm packages into web/node_modules" >&2
  (cd "$root/web" && PUPPETEER_SKIP_DOWNLOAD=1 npm ci --no-audit --no-fund --silent >/dev/null)
fi
# == end web
