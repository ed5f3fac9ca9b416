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
#include "cage.h"

#include <opensubdiv/far/primvarRefiner.h>

#include <cmath>

int main(int argc, char** argv) {
    if (argc != 5) { std::fprintf(stderr, "usage: osd_ref SCHEME BOUNDARY CREASE_METHOD REFINE_LEVEL < cage.obj\n"); return 2; }
    std::string scheme = argv[1], boundary = argv[2], method = argv[3];
    int refineLevel = std::atoi(argv[4]);

    ObjCage cage = readCage(std::cin);
    Sdc::Options options = sdcOptions(cage, boundary, method);
    Sdc::SchemeType type = schemeType(scheme);
    Far::TopologyDescriptor desc = describe(cage);
    auto const& pos = cage.pos;
    auto const& counts = cage.counts;
    auto const& creaseW = cage.creaseW;
    auto const& cornerW = cage.cornerW;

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
