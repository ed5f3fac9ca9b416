// OpenSubdiv Bfr counterpart of benches/tess.rs: for every face of the same cage, a
// Bfr::Surface from a RefinerSurfaceFactory (no refinement of the base mesh), a
// Bfr::Tessellation with the same uniform rate N, Surface::Evaluate (position and both
// partials, and the unit normal from them) at every tessellation coordinate, and the
// facets. Faces are tessellated independently (points on shared edges are evaluated by
// both faces, as in OpenSubdiv's bfr tutorials). float, as OpenSubdiv usually runs.
// THREADS threads each own a factory and take every THREADS-th face. Best of 3.
//
//   bfr_bench CAGE.obj RATE [THREADS]

#include <opensubdiv/bfr/refinerSurfaceFactory.h>
#include <opensubdiv/bfr/surface.h>
#include <opensubdiv/bfr/tessellation.h>

#include <algorithm>
#include <cmath>
#include <thread>

#include "cage.h"

using namespace OpenSubdiv;

struct Output {
    size_t triangles = 0, points = 0;
    double checksum = 0.0;
};

static void tessellate(const Far::TopologyRefiner& refiner, const std::vector<float>& positions,
                       int rate, int first, int stride, Output* out) {
    Bfr::RefinerSurfaceFactory<> factory(refiner);
    Bfr::Surface<float> surface;
    Bfr::Tessellation::Options options;
    options.SetFacetSize(3);
    std::vector<float> patchPoints, coords, P, N;
    std::vector<int> facets;
    int faces = refiner.GetLevel(0).GetNumFaces();
    for (int f = first; f < faces; f += stride) {
        if (!factory.InitVertexSurface(f, &surface)) continue;
        Bfr::Tessellation tess(surface.GetParameterization(), rate, options);
        int n = tess.GetNumCoords();
        coords.resize(2 * n);
        tess.GetCoords(coords.data());
        patchPoints.resize(3 * surface.GetNumPatchPoints());
        surface.PreparePatchPoints(positions.data(), 3, patchPoints.data(), 3);
        P.resize(3 * n);
        N.resize(3 * n);
        for (int i = 0; i < n; ++i) {
            float du[3], dv[3];
            surface.Evaluate(&coords[2 * i], patchPoints.data(), 3, &P[3 * i], du, dv);
            float x = du[1] * dv[2] - du[2] * dv[1], y = du[2] * dv[0] - du[0] * dv[2],
                  z = du[0] * dv[1] - du[1] * dv[0];
            float len = std::sqrt(x * x + y * y + z * z);
            N[3 * i] = x / len;
            N[3 * i + 1] = y / len;
            N[3 * i + 2] = z / len;
        }
        facets.resize(3 * tess.GetNumFacets());
        tess.GetFacets(facets.data());
        out->triangles += tess.GetNumFacets();
        out->points += n;
        out->checksum += P[0] + N[3 * (n - 1)];
    }
}

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: bfr_bench CAGE.obj RATE [THREADS]\n");
        return 2;
    }
    cage::Cage c = cage::read(argv[1]);
    int rate = std::atoi(argv[2]);
    int threads = argc > 3 ? std::atoi(argv[3]) : 1;
    Far::TopologyRefiner* refiner = cage::refiner(c);
    double best = 1e30;
    Output total;
    for (int rep = 0; rep < 3; ++rep) {
        std::vector<Output> outs(threads);
        auto t0 = std::chrono::steady_clock::now();
        std::vector<std::thread> pool;
        for (int t = 0; t < threads; ++t)
            pool.emplace_back(tessellate, std::cref(*refiner), std::cref(c.positions), rate, t,
                              threads, &outs[t]);
        for (auto& t : pool) t.join();
        best = std::min(best, cage::seconds_since(t0));
        total = Output();
        for (auto& o : outs) {
            total.triangles += o.triangles;
            total.points += o.points;
            total.checksum += o.checksum;
        }
    }
    double perS = total.triangles / best;
    std::printf("OpenSubdiv Bfr bench: %zu cage faces, rate %d: %zu triangles (%zu points evaluated), %d threads\n",
                c.faceSizes.size(), rate, total.triangles, total.points, threads);
    std::printf("  tessellate        %9.1f ms   (checksum %.4f)\n", best * 1e3, total.checksum);
    std::printf("  triangles/s       %9.3e\n", perS);
    std::printf("RESULT osd_tess_tris_per_s %.1f\n", perS);
    delete refiner;
    return 0;
}
