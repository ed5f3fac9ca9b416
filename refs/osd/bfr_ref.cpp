// Reference limit-surface evaluation from OpenSubdiv 3.5's Bfr for limn's tests:
// position and first derivatives at fixed (u, v) on every non-hole face.
//
// usage: bfr_ref SCHEME BOUNDARY CREASE_METHOD < cage.obj > out.txt
//
// Bfr approximates irregular regions by patches after at most "approx level" adaptive
// refinements; at the maximum (10) the sample points used here, away from face corners,
// lie in regular sub-patches, where Bfr is exact.
#include "cage.h"

#include <opensubdiv/bfr/refinerSurfaceFactory.h>
#include <opensubdiv/bfr/surface.h>

int main(int argc, char** argv) {
    if (argc != 4) { std::fprintf(stderr, "usage: bfr_ref SCHEME BOUNDARY CREASE_METHOD < cage.obj\n"); return 2; }
    std::string scheme = argv[1], boundary = argv[2], method = argv[3];
    ObjCage cage = readCage(std::cin);
    Sdc::Options options = sdcOptions(cage, boundary, method);
    Far::TopologyDescriptor desc = describe(cage);
    typedef Far::TopologyRefinerFactory<Far::TopologyDescriptor> Factory;
    Far::TopologyRefiner* refiner = Factory::Create(desc, Factory::Options(schemeType(scheme), options));
    if (!refiner) { std::fprintf(stderr, "OpenSubdiv rejected the cage\n"); return 1; }

    Bfr::SurfaceFactory::Options factoryOptions;
    factoryOptions.SetApproxLevelSmooth(10).SetApproxLevelSharp(10);
    Bfr::RefinerSurfaceFactory<> factory(*refiner, factoryOptions);

    std::vector<double> mesh;
    for (auto const& p : cage.pos) { mesh.push_back(p.x); mesh.push_back(p.y); mesh.push_back(p.z); }

    const double quadUV[][2] = {{0.3, 0.2}, {0.71, 0.45}, {0.13, 0.81}, {0.5, 0.5}, {0.93, 0.07}, {0.5, 0.0}, {0.37, 1.0},
                                 {0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}};
    const double triUV[][2] = {{0.3, 0.2}, {0.15, 0.6}, {0.55, 0.3}, {1.0 / 3, 1.0 / 3}, {0.5, 0.0}, {0.0, 0.62}, {0.4, 0.6},
                                {0.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}};
    const double subUV[][2] = {{0.3, 0.2}, {0.8, 0.6}, {0.5, 0.5}, {0.45, 0.0}, {0.0, 0.0}, {1.0, 1.0}};

    std::printf("# OpenSubdiv 3.%d Bfr reference: scheme %s boundary %s crease-method %s\n",
                OPENSUBDIV_VERSION_MINOR, scheme.c_str(), boundary.c_str(), method.c_str());
    std::vector<std::string> lines;
    Bfr::Surface<double> surface;
    for (int f = 0; f < refiner->GetLevel(0).GetNumFaces(); ++f) {
        if (!factory.InitVertexSurface(f, &surface) || !surface.IsValid()) continue;
        std::vector<double> patch(surface.GetNumPatchPoints() * 3);
        surface.PreparePatchPoints(mesh.data(), 3, patch.data(), 3);
        Bfr::Parameterization param = surface.GetParameterization();
        auto emit = [&](int sub, double su, double sv, double const uv[2], bool derivatives) {
            double P[3], Du[3], Dv[3];
            surface.Evaluate(uv, patch.data(), 3, P, Du, Dv);
            char buf[512];
            if (derivatives)
                std::snprintf(buf, sizeof buf, "%d %d %.17g %.17g %.12g %.12g %.12g %.12g %.12g %.12g %.12g %.12g %.12g", f, sub, su, sv,
                              P[0], P[1], P[2], Du[0], Du[1], Du[2], Dv[0], Dv[1], Dv[2]);
            else
                std::snprintf(buf, sizeof buf, "%d %d %.17g %.17g %.12g %.12g %.12g nan nan nan nan nan nan", f, sub, su, sv, P[0], P[1], P[2]);
            lines.push_back(buf);
        };
        if (param.HasSubFaces()) {
            for (int s = 0; s < param.GetFaceSize(); ++s) {
                for (auto const& st : subUV) {
                    double uv[2];
                    param.ConvertNormalizedSubFaceToCoord(s, st, uv);
                    emit(s, st[0], st[1], uv, false);
                }
            }
        } else if (param.GetType() == Bfr::Parameterization::TRI) {
            for (auto const& uv : triUV) emit(-1, uv[0], uv[1], uv, true);
        } else {
            for (auto const& uv : quadUV) emit(-1, uv[0], uv[1], uv, true);
        }
    }
    std::printf("eval %d\n", (int)lines.size());
    for (auto const& l : lines) std::printf("%s\n", l.c_str());
    delete refiner;
    return 0;
}
