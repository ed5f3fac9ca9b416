#!/bin/sh
# Build the OpenMesh modified-butterfly reference generator (Debian libopenmesh-dev).
set -e
cd "$(dirname "$0")"
if [ ! -f /usr/include/OpenMesh/Tools/Subdivider/Uniform/ModifiedButterFlyT.hh ]; then
    apt-get update && apt-get install -y libopenmesh-dev g++
fi
g++ -O2 -std=c++17 -o butterfly_ref butterfly_ref.cpp -lOpenMeshCore -lOpenMeshTools
echo "built $(pwd)/butterfly_ref"
