#!/usr/bin/env bash
# The container recipe's build step, kept as a script so that CI runs it and it cannot rot:
# builds terrell (release, the locked dependencies) and installs the stripped binary into
# DEST/terrell. usage: deploy/kubernetes/build.sh DEST
set -euo pipefail
dest=$1
cd "$(dirname "$0")/../.."
cargo build --release --locked
mkdir -p "$dest"
cp target/release/terrell "$dest/terrell"
strip "$dest/terrell" 2>/dev/null || true
"$dest/terrell" scenes >/dev/null
echo "$dest/terrell"
