#!/usr/bin/env python3
"""Runs an app for run_app_test.cmake: run_limited.py FSIZE APP ARGS...

FSIZE > 0 sets RLIMIT_FSIZE (the largest file the app may write, in bytes) for the app, to test
write failures; 0 leaves it unlimited. An argument "<empty>" is passed as the empty string
(CMake lists cannot carry one)."""
import os
import resource
import sys

fsize = int(sys.argv[1])
if fsize > 0:
    resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))
args = ["" if a == "<empty>" else a for a in sys.argv[2:]]
os.execv(args[0], args)
