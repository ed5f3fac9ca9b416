// Reads the benchmark cage written by `cargo bench --bench subdiv -- --cage-out FILE`
// (OBJ: `v`, `f` with 1-based indices, `t crease 2/1/0 a b s` with 0-based indices) into
// an OpenSubdiv Far::TopologyRefiner with Catmull-Clark, edge-and-corner boundaries and
// uniform creasing (limn's defaults).
#pragma once

#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace cage {

using namespace OpenSubdiv;

struct Cage {
    std::vector<float> positions;  // xyz per vertex
    std::vector<int> faceSizes, faceIndices;
    std::vector<int> creasePairs;
    std::vector<float> creaseWeights;
};

inline Cage read(const char* path) {
    std::ifstream in(path);
    if (!in) {
        std::fprintf(stderr, "cannot open %s\n", path);
        std::exit(2);
    }
    Cage c;
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream s(line);
        std::string tag;
        s >> tag;
        if (tag == "v") {
            double x, y, z;
            s >> x >> y >> z;
            c.positions.insert(c.positions.end(), {float(x), float(y), float(z)});
        } else if (tag == "f") {
            std::string item;
            int n = 0;
            while (s >> item) {
                c.faceIndices.push_back(std::stoi(item) - 1);
                ++n;
            }
            c.faceSizes.push_back(n);
        } else if (tag == "t") {
            std::string name, counts;
            s >> name >> counts;
            if (name == "crease") {
                int a, b;
                float w;
                s >> a >> b >> w;
                c.creasePairs.insert(c.creasePairs.end(), {a, b});
                c.creaseWeights.push_back(w);
            }
        }
    }
    return c;
}

inline Far::TopologyRefiner* refiner(const Cage& c) {
    Far::TopologyDescriptor d;
    d.numVertices = int(c.positions.size() / 3);
    d.numFaces = int(c.faceSizes.size());
    d.numVertsPerFace = c.faceSizes.data();
    d.vertIndicesPerFace = c.faceIndices.data();
    d.numCreases = int(c.creaseWeights.size());
    d.creaseVertexIndexPairs = c.creasePairs.data();
    d.creaseWeights = c.creaseWeights.data();
    Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
    sdc.SetCreasingMethod(Sdc::Options::CREASE_UNIFORM);
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    return Factory::Create(d, Factory::Options(Sdc::SCHEME_CATMARK, sdc));
}

inline double seconds_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace cage
