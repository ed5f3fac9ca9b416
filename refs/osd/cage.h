// Shared by the reference programs: an OBJ cage with OpenSubdiv/RenderMan `t` tags,
// read independently of limn, and its Far::TopologyDescriptor.
#pragma once
#include <opensubdiv/version.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

using namespace OpenSubdiv;

struct V3 {
    double x = 0, y = 0, z = 0;
    void Clear(void* = nullptr) { x = y = z = 0; }
    void AddWithWeight(V3 const& s, float w) { x += w * s.x; y += w * s.y; z += w * s.z; }
};

inline float sharp(const std::string& w) {
    if (w == "inf" || w == "+inf" || w == "infinity") return 10.0f;
    float s = std::stof(w);
    return s > 10.0f ? 10.0f : s;
}

struct ObjCage {
    std::vector<V3> pos;
    std::vector<int> counts, indices, creasePairs, corners, holes;
    std::vector<float> creaseW, cornerW;
    std::string tagBoundary, tagMethod;
};

inline ObjCage readCage(std::istream& input) {
    ObjCage cage;
    auto& pos = cage.pos; auto& counts = cage.counts; auto& indices = cage.indices;
    auto& creasePairs = cage.creasePairs; auto& creaseW = cage.creaseW; auto& corners = cage.corners;
    auto& cornerW = cage.cornerW; auto& holes = cage.holes; auto& tagBoundary = cage.tagBoundary;
    auto& tagMethod = cage.tagMethod;
    std::string line;
    while (std::getline(input, line)) {
        std::istringstream in(line);
        std::string kw;
        if (!(in >> kw)) continue;
        if (kw == "v") { V3 p; in >> p.x >> p.y >> p.z; pos.push_back(p); }
        else if (kw == "f") {
            std::string w; int n = 0;
            while (in >> w) { indices.push_back(std::stoi(w.substr(0, w.find('/'))) - 1); ++n; }
            counts.push_back(n);
        } else if (kw == "t") {
            std::string name, c; in >> name >> c;
            int ni = 0, nf = 0, ns = 0; std::sscanf(c.c_str(), "%d/%d/%d", &ni, &nf, &ns);
            std::vector<int> ints(ni); std::vector<std::string> fl(nf), st(ns);
            for (auto& i : ints) in >> i;
            for (auto& f : fl) in >> f;
            for (auto& s : st) in >> s;
            if (name == "crease") {
                for (int k = 0; k + 1 < ni; ++k) {
                    creasePairs.push_back(ints[k]); creasePairs.push_back(ints[k + 1]);
                    creaseW.push_back(sharp(fl[nf == 1 ? 0 : k]));
                }
            } else if (name == "corner") {
                for (int k = 0; k < ni; ++k) { corners.push_back(ints[k]); cornerW.push_back(sharp(fl[nf == 1 ? 0 : k])); }
            } else if (name == "hole") {
                for (int f : ints) holes.push_back(f);
            } else if (name == "interpolateboundary") {
                tagBoundary = ints[0] == 0 ? "none" : ints[0] == 1 ? "edge-and-corner" : "edge-only";
            } else if (name == "creasemethod") {
                tagMethod = st[0] == "chaikin" ? "chaikin" : "uniform";
            }
        }
    }
    return cage;
}

inline Far::TopologyDescriptor describe(ObjCage& c) {
    Far::TopologyDescriptor desc;
    desc.numVertices = (int)c.pos.size();
    desc.numFaces = (int)c.counts.size();
    desc.numVertsPerFace = c.counts.data();
    desc.vertIndicesPerFace = c.indices.data();
    desc.numCreases = (int)c.creaseW.size();
    desc.creaseVertexIndexPairs = c.creasePairs.data();
    desc.creaseWeights = c.creaseW.data();
    desc.numCorners = (int)c.cornerW.size();
    desc.cornerVertexIndices = c.corners.data();
    desc.cornerWeights = c.cornerW.data();
    desc.numHoles = (int)c.holes.size();
    desc.holeIndices = c.holes.data();
    return desc;
}

inline Sdc::Options sdcOptions(ObjCage const& c, std::string& boundary, std::string& method) {
    if (boundary == "tag") boundary = c.tagBoundary.empty() ? "edge-and-corner" : c.tagBoundary;
    if (method == "tag") method = c.tagMethod.empty() ? "uniform" : c.tagMethod;
    Sdc::Options options;
    options.SetVtxBoundaryInterpolation(boundary == "none" ? Sdc::Options::VTX_BOUNDARY_NONE
                                        : boundary == "edge-only" ? Sdc::Options::VTX_BOUNDARY_EDGE_ONLY
                                                                  : Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
    options.SetCreasingMethod(method == "chaikin" ? Sdc::Options::CREASE_CHAIKIN : Sdc::Options::CREASE_UNIFORM);
    return options;
}

inline Sdc::SchemeType schemeType(std::string const& scheme) {
    return scheme == "loop" ? Sdc::SCHEME_LOOP : scheme == "bilinear" ? Sdc::SCHEME_BILINEAR : Sdc::SCHEME_CATMARK;
}
