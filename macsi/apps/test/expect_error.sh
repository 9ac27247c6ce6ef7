#!/usr/bin/env bash
# Runs a command that must fail with exactly one error line matching a pattern.
# Usage: expect_error.sh PATTERN COMMAND [ARGS...]
set -u
pattern=$1; shift
err=$("$@" 2>&1 >/dev/null)
code=$?
if [ $code -eq 0 ]; then echo "expected failure, got exit 0: $*"; exit 1; fi
lines=$(printf '%s\n' "$err" | grep -c .)
if [ "$lines" -ne 1 ]; then echo "expected one error line, got $lines:"; printf '%s\n' "$err"; exit 1; fi
if ! printf '%s\n' "$err" | grep -Eq -- "$pattern"; then echo "error does not match '$pattern': $err"; exit 1; fi
echo "ok (exit $code): $err"
