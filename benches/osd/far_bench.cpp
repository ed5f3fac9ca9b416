// OpenSubdiv Far counterpart of benches/subdiv.rs: the same cage, RefineUniform(4),
// PrimvarRefiner::Interpolate per level, then PrimvarRefiner::Limit (positions and both
// tangents; the unit normal from their cross product, as limn returns a normal). Single
// thread (Far's PrimvarRefiner is serial). float primvars (OpenSubdiv's usual choice;
// limn works in f64). Best of 3.
//
//   far_bench CAGE.obj

#include <opensubdiv/far/primvarRefiner.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "cage.h"

using namespace OpenSubdiv;

struct Vertex {
    float p[3];
    void Clear(void* = nullptr) { p[0] = p[1] = p[2] = 0.0f; }
    void AddWithWeight(const Vertex& s, float w) {
        p[0] += w * s.p[0];
        p[1] += w * s.p[1];
        p[2] += w * s.p[2];
    }
};

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: far_bench CAGE.obj\n");
        return 2;
    }
    const int level = 4;
    cage::Cage c = cage::read(argv[1]);
    double bestRefine = 1e30, bestTotal = 1e30;
    size_t faces = 0, vertices = 0;
    double checksum = 0.0;
    for (int rep = 0; rep < 3; ++rep) {
        // Base topology construction is not timed (limn's SubdivSurface::new is not either).
        Far::TopologyRefiner* refiner = cage::refiner(c);
        auto t0 = std::chrono::steady_clock::now();
        Far::TopologyRefiner::UniformOptions uniform(level);
        uniform.fullTopologyInLastLevel = true;  // Limit() needs the last level's full topology
        refiner->RefineUniform(uniform);
        std::vector<Vertex> buffer(refiner->GetNumVerticesTotal());
        std::memcpy(buffer.data(), c.positions.data(), c.positions.size() * sizeof(float));
        Far::PrimvarRefiner primvar(*refiner);
        Vertex* src = buffer.data();
        for (int l = 1; l <= level; ++l) {
            Vertex* dst = src + refiner->GetLevel(l - 1).GetNumVertices();
            primvar.Interpolate(l, src, dst);
            src = dst;
        }
        double refineTime = cage::seconds_since(t0);
        int n = refiner->GetLevel(level).GetNumVertices();
        std::vector<Vertex> limit(n), du(n), dv(n);
        primvar.Limit(src, limit, du, dv);
        std::vector<float> normals(3 * n);
        for (int i = 0; i < n; ++i) {
            const float* a = du[i].p;
            const float* b = dv[i].p;
            float x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2],
                  z = a[0] * b[1] - a[1] * b[0];
            float len = std::sqrt(x * x + y * y + z * z);
            normals[3 * i] = x / len;
            normals[3 * i + 1] = y / len;
            normals[3 * i + 2] = z / len;
        }
        double total = cage::seconds_since(t0);
        bestRefine = std::min(bestRefine, refineTime);
        bestTotal = std::min(bestTotal, total);
        faces = refiner->GetLevel(level).GetNumFaces();
        vertices = n;
        checksum = limit[n / 2].p[0] + normals[3 * (n / 3)];
        delete refiner;
    }
    std::printf("OpenSubdiv Far bench: %zu cage faces, level %d: %zu faces, %zu limit points, 1 thread\n",
                c.faceSizes.size(), level, faces, vertices);
    std::printf("  refine only            %9.1f ms\n", bestRefine * 1e3);
    std::printf("  refine + limit points  %9.1f ms   (checksum %.6f)\n", bestTotal * 1e3, checksum);
    std::printf("RESULT osd_refine_limit_ms %.3f\n", bestTotal * 1e3);
    return 0;
}
