#!/bin/sh
# Build the OpenSubdiv reference generator against Debian's libosd-dev.
set -e
cd "$(dirname "$0")"
if [ ! -f /usr/include/opensubdiv/far/primvarRefiner.h ]; then
    apt-get update && apt-get install -y libosd-dev g++
fi
g++ -O2 -std=c++14 -o osd_ref osd_ref.cpp -losdCPU
g++ -O2 -std=c++14 -o bfr_ref bfr_ref.cpp -losdCPU
echo "built $(pwd)/osd_ref"
if [ ! -f /usr/include/opensubdiv/bfr/surface.h ]; then
    apt-get update && apt-get install -y libosd-dev g++
fi
g++ -O2 -std=c++14 -o bfr_eval bfr_eval.cpp -losdCPU
echo "built $(pwd)/bfr_eval"
