// Reference data from OpenSubdiv 3.5 (Far) for limn's tests: limit points + normals of
// every cage vertex and a uniformly refined mesh. Independent of limn: it reads the OBJ
// and its `t` tags itself and uses only OpenSubdiv to subdivide.
//
// usage: osd_ref SCHEME BOUNDARY CREASE_METHOD REFINE_LEVEL < cage.obj > out.txt
//   SCHEME catmull-clark|loop|bilinear; BOUNDARY none|edge-only|edge-and-corner|tag;
//   CREASE_METHOD uniform|chaikin|tag ("tag": what the OBJ says, else OpenSubdiv's default)
//
// Limits: Far::PrimvarRefiner::Limit is only exact where the subdivision rules around a
// vertex no longer change, so we first refine ceil(max semi-sharp sharpness) levels
// (at least 1 for Catmull-Clark cages with non-quads), then apply the limit masks to the
// descendants of the cage vertices.
#include <opensubdiv/version.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <cmath>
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

static float sharp(const std::string& w) {
    if (w == "inf" || w == "+inf" || w == "infinity") return 10.0f;
    float s = std::stof(w);
    return s > 10.0f ? 10.0f : s;
}

int main(int argc, char** argv) {
    if (argc != 5) { std::fprintf(stderr, "usage: osd_ref SCHEME BOUNDARY CREASE_METHOD REFINE_LEVEL < cage.obj\n"); return 2; }
    std::string scheme = argv[1], boundary = argv[2], method = argv[3];
    int refineLevel = std::atoi(argv[4]);

    std::vector<V3> pos;
    std::vector<int> counts, indices, creasePairs, corners, holes;
    std::vector<float> creaseW, cornerW;
    std::string tagBoundary, tagMethod;
    std::string line;
    while (std::getline(std::cin, line)) {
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
    if (boundary == "tag") boundary = tagBoundary.empty() ? "edge-and-corner" : tagBoundary;
    if (method == "tag") method = tagMethod.empty() ? "uniform" : tagMethod;

    Sdc::SchemeType type = scheme == "loop" ? Sdc::SCHEME_LOOP : scheme == "bilinear" ? Sdc::SCHEME_BILINEAR : Sdc::SCHEME_CATMARK;
    Sdc::Options options;
    options.SetVtxBoundaryInterpolation(boundary == "none" ? Sdc::Options::VTX_BOUNDARY_NONE
                                        : boundary == "edge-only" ? Sdc::Options::VTX_BOUNDARY_EDGE_ONLY
                                                                  : Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
    options.SetCreasingMethod(method == "chaikin" ? Sdc::Options::CREASE_CHAIKIN : Sdc::Options::CREASE_UNIFORM);

    Far::TopologyDescriptor desc;
    desc.numVertices = (int)pos.size();
    desc.numFaces = (int)counts.size();
    desc.numVertsPerFace = counts.data();
    desc.vertIndicesPerFace = indices.data();
    desc.numCreases = (int)creaseW.size();
    desc.creaseVertexIndexPairs = creasePairs.data();
    desc.creaseWeights = creaseW.data();
    desc.numCorners = (int)cornerW.size();
    desc.cornerVertexIndices = corners.data();
    desc.cornerWeights = cornerW.data();
    desc.numHoles = (int)holes.size();
    desc.holeIndices = holes.data();

    typedef Far::TopologyRefinerFactory<Far::TopologyDescriptor> Factory;
    float maxSemi = 0;
    for (float w : creaseW) if (w < 10.0f && w > maxSemi) maxSemi = w;
    for (float w : cornerW) if (w < 10.0f && w > maxSemi) maxSemi = w;
    bool nonQuads = false;
    for (int c : counts) nonQuads |= (c != 4);
    int limitLevel = (int)std::ceil(maxSemi);
    if (type == Sdc::SCHEME_CATMARK && nonQuads && limitLevel < 1) limitLevel = 1;

    // Far::PrimvarRefiner::Limit applies to the finest level, so one refiner per use.
    auto refine = [&](int levels, std::vector<V3>& finest) -> Far::TopologyRefiner* {
        Far::TopologyRefiner* r = Factory::Create(desc, Factory::Options(type, options));
        if (!r) { std::fprintf(stderr, "OpenSubdiv rejected the cage\n"); std::exit(1); }
        Far::TopologyRefiner::UniformOptions uo(levels);
        uo.fullTopologyInLastLevel = true;
        r->RefineUniform(uo);
        std::vector<V3> src = pos;
        Far::PrimvarRefiner primvar(*r);
        for (int l = 1; l <= levels; ++l) {
            std::vector<V3> dst(r->GetLevel(l).GetNumVertices());
            primvar.Interpolate(l, src, dst);
            src.swap(dst);
        }
        finest = src;
        return r;
    };
    std::vector<V3> limitSrc, refined;
    Far::TopologyRefiner* limitRefiner = refine(limitLevel, limitSrc);
    Far::TopologyRefiner* refiner = refine(refineLevel, refined);

    std::printf("# OpenSubdiv 3.%d reference: scheme %s boundary %s crease-method %s limit-level %d refine-level %d\n",
                OPENSUBDIV_VERSION_MINOR, scheme.c_str(), boundary.c_str(), method.c_str(), limitLevel, refineLevel);

    // Limit points of the cage vertices (vertex children keep their index at each level).
    Far::TopologyLevel const& L = limitRefiner->GetLevel(limitLevel);
    std::vector<V3> lp(L.GetNumVertices()), t1(L.GetNumVertices()), t2(L.GetNumVertices());
    Far::PrimvarRefiner(*limitRefiner).Limit(limitSrc, lp, t1, t2);
    std::printf("limit %d\n", (int)pos.size());
    for (int v = 0; v < (int)pos.size(); ++v) {
        bool hasLimit = false;
        auto faces = L.GetVertexFaces(v);
        for (int i = 0; i < faces.size(); ++i) hasLimit |= !L.IsFaceHole(faces[i]);
        int rule = (int)L.GetVertexRule(v);
        const char* ruleName = rule == 1 ? "smooth" : rule == 2 ? "dart" : rule == 4 ? "crease" : rule == 8 ? "corner" : "unknown";
        bool boundaryVertex = L.IsVertexBoundary(v);
        if (!hasLimit) { std::printf("nan nan nan nan nan nan %s %d\n", ruleName, (int)boundaryVertex); continue; }
        V3 a = t1[v], b = t2[v];
        double nx = a.y * b.z - a.z * b.y, ny = a.z * b.x - a.x * b.z, nz = a.x * b.y - a.y * b.x;
        double len = std::sqrt(nx * nx + ny * ny + nz * nz);
        if (len > 0) { nx /= len; ny /= len; nz /= len; }
        std::printf("%.9g %.9g %.9g %.9g %.9g %.9g %s %d\n", lp[v].x, lp[v].y, lp[v].z, nx, ny, nz, ruleName, (int)boundaryVertex);
    }

    // The refined mesh at refineLevel, hole faces left out.
    Far::TopologyLevel const& R = refiner->GetLevel(refineLevel);
    int faces = 0;
    for (int f = 0; f < R.GetNumFaces(); ++f) faces += !R.IsFaceHole(f);
    std::printf("refined %d %d\n", R.GetNumVertices(), faces);
    for (auto const& p : refined) std::printf("%.9g %.9g %.9g\n", p.x, p.y, p.z);
    for (int f = 0; f < R.GetNumFaces(); ++f) {
        if (R.IsFaceHole(f)) continue;
        auto fv = R.GetFaceVertices(f);
        std::printf("%d", fv.size());
        for (int i = 0; i < fv.size(); ++i) std::printf(" %d", fv[i]);
        std::printf("\n");
    }
    delete refiner;
    delete limitRefiner;
    return 0;
}
