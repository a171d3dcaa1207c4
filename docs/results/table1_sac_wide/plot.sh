#!/bin/sh
# Re-draws every figure of this report from its gnuplot script and data (needs gnuplot;
# Debian: gnuplot-nox). Written by `btrl report`.
set -e
cd "$(dirname "$0")"
gnuplot fig4a.gp
