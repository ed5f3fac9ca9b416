// Modified butterfly reference: reads a triangle cage OBJ (v/f lines; `t` tags ignored)
// on stdin, applies OpenMesh::Subdivider::Uniform::ModifiedButterflyT 1 and 2 times and
// writes both refined meshes:
//   level L vertices N faces M
//   N lines "x y z", M lines "3 i0 i1 i2" (0-based)
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/ModifiedButterFlyT.hh>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

struct Traits : OpenMesh::DefaultTraits {
    typedef OpenMesh::Vec3d Point;
};
typedef OpenMesh::TriMesh_ArrayKernelT<Traits> Mesh;

static Mesh read_obj(std::istream& in) {
    Mesh m;
    std::vector<Mesh::VertexHandle> vs;
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream s(line);
        std::string tag;
        s >> tag;
        if (tag == "v") {
            double x, y, z;
            s >> x >> y >> z;
            vs.push_back(m.add_vertex(Mesh::Point(x, y, z)));
        } else if (tag == "f") {
            std::vector<Mesh::VertexHandle> f;
            std::string w;
            while (s >> w) f.push_back(vs[std::stoi(w.substr(0, w.find('/'))) - 1]);
            if (f.size() != 3 || !m.add_face(f).is_valid()) {
                std::cerr << "OpenMesh rejected a face\n";
                std::exit(1);
            }
        }
    }
    return m;
}

static void write(const Mesh& m, int level) {
    std::printf("level %d vertices %zu faces %zu\n", level, m.n_vertices(), m.n_faces());
    for (auto v : m.vertices()) {
        const Mesh::Point& p = m.point(v);
        std::printf("%.17g %.17g %.17g\n", p[0], p[1], p[2]);
    }
    for (auto f : m.faces()) {
        std::printf("3");
        for (auto v : m.fv_range(f)) std::printf(" %d", v.idx());
        std::printf("\n");
    }
}

int main() {
    Mesh cage = read_obj(std::cin);
    for (int level = 1; level <= 2; ++level) {
        Mesh m = cage;
        OpenMesh::Subdivider::Uniform::ModifiedButterflyT<Mesh> butterfly;
        butterfly.attach(m);
        butterfly(level);
        butterfly.detach();
        write(m, level);
    }
    return 0;
}
