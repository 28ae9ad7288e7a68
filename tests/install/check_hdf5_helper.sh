#!/usr/bin/env bash
# An installed reader of HDF5 files uses its installed helper process
# (io/hdf5_isolated.cpp): COMMAND FILE.h5 succeeds; with the helper swapped
# for one that crashes, it fails with the reader's "libhdf5 crashed" error
# (not a crash of its own); then the helper is put back.
#   check_hdf5_helper.sh HELPER FILE.h5 COMMAND...
set -euo pipefail
helper=$1 h5=$2
shift 2
fail() { echo "FAIL: $*" >&2; exit 1; }
[ -x "$helper" ] || fail "no HDF5 reader helper at $helper"
"$@" "$h5" >/dev/null 2>&1 || fail "$* $h5 with the installed helper"
mv "$helper" "$helper.real"
trap 'mv "$helper.real" "$helper"' EXIT
printf '#!/bin/sh\nkill -SEGV $$\n' >"$helper"
chmod +x "$helper"
rc=0
err=$("$@" "$h5" 2>&1 >/dev/null) || rc=$?
[ "$rc" -ne 0 ] && [ "$rc" -lt 128 ] || fail "$* $h5 with a crashing helper: exit code $rc (expected an error)"
grep -q "libhdf5 crashed on this file" <<<"$err" || fail "$* $h5 did not read through $helper: $err"
echo "hdf5 helper: ok ($helper)"
