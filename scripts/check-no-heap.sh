#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Fails when a library archive references a heap or stack-allocation symbol.
# Usage: check-no-heap.sh NM ARCHIVE
set -euo pipefail
nm=$1
lib=$2
# The archive must define the library's symbols, so a wrong nm or an empty
# archive cannot pass silently.
defined=$("$nm" --defined-only "$lib")
if ! grep -qE ' T ccal_rodrigues$' <<< "$defined"; then
  echo "check-no-heap: $lib defines no ccal_rodrigues (wrong nm or archive?)" >&2
  exit 1
fi
undefined=$("$nm" -u "$lib")
bad=$(awk '{print $NF}' <<< "$undefined" |
      grep -xE '(malloc|calloc|realloc|free|alloca|sbrk|_sbrk|_malloc_r|_free_r|_calloc_r|_realloc_r|__builtin_alloca)' || true)
if [ -n "$bad" ]; then
  echo "check-no-heap: $lib references: $bad" >&2
  exit 1
fi
echo "check-no-heap: $lib references no heap symbol"
