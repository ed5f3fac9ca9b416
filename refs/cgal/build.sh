#!/bin/sh
# Build the CGAL Doo-Sabin reference generator (CGAL 5.5 is header-only: libcgal-dev).
set -e
cd "$(dirname "$0")"
if [ ! -f /usr/include/CGAL/subdivision_method_3.h ]; then
    apt-get update && apt-get install -y libcgal-dev libgmp-dev libmpfr-dev g++
fi
g++ -O2 -std=c++17 -o ds_ref ds_ref.cpp -lgmp -lmpfr
echo "built $(pwd)/ds_ref"
