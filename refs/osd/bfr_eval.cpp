// Reference limit-surface samples from OpenSubdiv 3.5's Bfr for limn's tests: for every
// cage face, position and unit normal on a fixed grid of (u, v), per sub-face for faces
// that Bfr splits. Independent of limn: it reads the OBJ and its `t` tags itself and uses
// only OpenSubdiv (Far::TopologyRefiner for the topology, Bfr for the evaluation).
//
// usage: bfr_eval SCHEME BOUNDARY CREASE_METHOD < cage.obj > out.txt
//   SCHEME catmull-clark|loop|bilinear; BOUNDARY none|edge-only|edge-and-corner|tag;
//   CREASE_METHOD uniform|chaikin|tag ("tag": what the OBJ says, else OpenSubdiv's default)
//
// Parameterization. Bfr gives a face of the scheme's regular size one (u, v) domain
// (QUAD: [0,1]^2, corner i at vertex i; TRI: u, v >= 0, u + v <= 1). Any other face
// is QUAD_SUBFACES: one quad sub-face per corner, laid out as tiles in one (u, v) plane.
// limn addresses sub-face i of such a face directly as (face, Some(i), (s, t)) with
// (0,0) at vertex i, (1,0) at the midpoint of edge i -> i+1, (0,1) at the midpoint of
// edge i-1 -> i and (1,1) at the face centre, which is Bfr's "normalized sub-face"
// (Ptex) coordinate. So for sub-face samples we take limn's (s, t), convert it with
// Parameterization::ConvertNormalizedSubFaceToCoord(i, (s, t)) to Bfr's tiled (u, v)
// and evaluate there; the file stores limn's (i, s, t). The orientation is checked
// below against Bfr's own GetVertexCoord / GetEdgeCoord / GetCenterCoord.
//
// Output: a header line, then per face either `face F none` (no limit surface: a hole,
// or a face touching the boundary under boundary `none`) or `face F N` followed by N
// sample lines `SUBFACE S T px py pz nx ny nz` (SUBFACE -1 for an unsplit face; the
// normal is normalize(Du x Dv), `nan` where Du x Dv vanishes).
#include <opensubdiv/version.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#include <opensubdiv/bfr/refinerSurfaceFactory.h>
#include <opensubdiv/bfr/surface.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

using namespace OpenSubdiv;

static float sharp(const std::string& w) {
    if (w == "inf" || w == "+inf" || w == "infinity") return 10.0f;
    float s = std::stof(w);
    return s > 10.0f ? 10.0f : s;
}

// The sample grid, in the face's (or sub-face's) own coordinates. Values are exact in
// f32 so limn evaluates at the very same parameters: quarters (corners, edge points,
// the centre) plus two off-grid interior points.
static std::vector<std::pair<double, double>> quad_grid() {
    std::vector<std::pair<double, double>> g;
    for (int j = 0; j <= 4; ++j)
        for (int i = 0; i <= 4; ++i) g.push_back({i / 4.0, j / 4.0});
    g.push_back({0.1875, 0.6875});
    g.push_back({0.8125, 0.3125});
    return g;
}
static std::vector<std::pair<double, double>> tri_grid() {
    std::vector<std::pair<double, double>> g;
    for (int j = 0; j <= 4; ++j)
        for (int i = 0; i + j <= 4; ++i) g.push_back({i / 4.0, j / 4.0});
    g.push_back({0.1875, 0.6875});
    g.push_back({0.5625, 0.3125});
    return g;
}

int main(int argc, char** argv) {
    if (argc != 4) { std::fprintf(stderr, "usage: bfr_eval SCHEME BOUNDARY CREASE_METHOD < cage.obj\n"); return 2; }
    std::string scheme = argv[1], boundary = argv[2], method = argv[3];

    std::vector<double> pos;
    std::vector<int> counts, indices, creasePairs, corners, holes;
    std::vector<float> creaseW, cornerW;
    std::string tagBoundary, tagMethod;
    std::string line;
    while (std::getline(std::cin, line)) {
        std::istringstream in(line);
        std::string kw;
        if (!(in >> kw)) continue;
        if (kw == "v") { double x, y, z; in >> x >> y >> z; pos.push_back(x); pos.push_back(y); pos.push_back(z); }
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
    desc.numVertices = (int)pos.size() / 3;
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
    Far::TopologyRefiner* refiner = Factory::Create(desc, Factory::Options(type, options));
    if (!refiner) { std::fprintf(stderr, "OpenSubdiv rejected the cage\n"); return 1; }

    const int approx = 10;
    Bfr::RefinerSurfaceFactory<>::Options factoryOptions;
    factoryOptions.SetApproxLevelSmooth(approx).SetApproxLevelSharp(approx);
    Bfr::RefinerSurfaceFactory<> factory(*refiner, factoryOptions);

    std::printf("# OpenSubdiv 3.%d Bfr reference: scheme %s boundary %s crease-method %s approx-smooth %d approx-sharp %d\n",
                OPENSUBDIV_VERSION_MINOR, scheme.c_str(), boundary.c_str(), method.c_str(), approx, approx);
    std::printf("faces %d\n", desc.numFaces);
    Bfr::Surface<double> surface;
    std::vector<double> patchPoints;
    for (int f = 0; f < desc.numFaces; ++f) {
        if (!factory.InitVertexSurface<double>(f, &surface)) { std::printf("face %d none\n", f); continue; }
        patchPoints.resize(3 * surface.GetNumPatchPoints());
        surface.PreparePatchPoints(pos.data(), 3, patchPoints.data(), 3);
        Bfr::Parameterization param = surface.GetParameterization();
        int n = param.GetFaceSize();
        bool split = param.HasSubFaces();
        bool tri = param.GetType() == Bfr::Parameterization::TRI;
        auto grid = tri ? tri_grid() : quad_grid();
        if (split) {
            // limn's sub-face corners (vertex i, mid-edge i, centre, mid-edge i-1) must be
            // Bfr's: otherwise the conversion documented above is wrong.
            for (int i = 0; i < n; ++i) {
                double st[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, uv[4][2], expect[4][2];
                for (int k = 0; k < 4; ++k) param.ConvertNormalizedSubFaceToCoord<double>(i, st[k], uv[k]);
                param.GetVertexCoord<double>(i, expect[0]);
                param.GetEdgeCoord<double>(i, 0.5, expect[1]);
                param.GetCenterCoord<double>(expect[2]);
                param.GetEdgeCoord<double>((i + n - 1) % n, 0.5, expect[3]);
                // Bfr's edge and centre coordinates may fall in a neighbouring tile, so
                // compare the surface points, which differ between the four corners.
                for (int k = 0; k < 4; ++k) {
                    double a[3], b[3];
                    surface.Evaluate(uv[k], patchPoints.data(), 3, a);
                    surface.Evaluate(expect[k], patchPoints.data(), 3, b);
                    double d = std::fabs(a[0] - b[0]) + std::fabs(a[1] - b[1]) + std::fabs(a[2] - b[2]);
                    if (!(d < 1e-9)) {
                        std::fprintf(stderr, "face %d sub-face %d corner %d: (%g, %g) is not Bfr's (%g, %g)\n",
                                     f, i, k, uv[k][0], uv[k][1], expect[k][0], expect[k][1]);
                        return 1;
                    }
                }
            }
        }
        int subfaces = split ? n : 1;
        std::printf("face %d %d\n", f, subfaces * (int)grid.size());
        for (int i = 0; i < subfaces; ++i) {
            for (auto const& g : grid) {
                double st[2] = {g.first, g.second}, uv[2] = {g.first, g.second};
                if (split) param.ConvertNormalizedSubFaceToCoord<double>(i, st, uv);
                double P[3], Du[3], Dv[3];
                surface.Evaluate(uv, patchPoints.data(), 3, P, Du, Dv);
                double nx = Du[1] * Dv[2] - Du[2] * Dv[1], ny = Du[2] * Dv[0] - Du[0] * Dv[2], nz = Du[0] * Dv[1] - Du[1] * Dv[0];
                double len = std::sqrt(nx * nx + ny * ny + nz * nz);
                double scale = std::sqrt(Du[0] * Du[0] + Du[1] * Du[1] + Du[2] * Du[2]) *
                               std::sqrt(Dv[0] * Dv[0] + Dv[1] * Dv[1] + Dv[2] * Dv[2]);
                std::printf("%d %.10g %.10g %.10g %.10g %.10g", split ? i : -1, st[0], st[1], P[0], P[1], P[2]);
                if (len > 1e-9 * scale && len > 0) std::printf(" %.10g %.10g %.10g\n", nx / len, ny / len, nz / len);
                else std::printf(" nan nan nan\n");
            }
        }
    }
    delete refiner;
    return 0;
}
