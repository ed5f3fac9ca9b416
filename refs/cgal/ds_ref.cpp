// Doo-Sabin reference: reads a cage OBJ (v/f lines; `t` tags ignored) on stdin, applies
// CGAL::Subdivision_method_3::DooSabin_subdivision 1 and 2 times, and writes both
// refined meshes:
//   level L vertices N faces M
//   N lines "x y z", M lines "k i0 .. ik-1" (0-based)
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/subdivision_method_3.h>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>
#include <cstdio>

typedef CGAL::Simple_cartesian<double> Kernel;
typedef Kernel::Point_3 Point;
typedef CGAL::Surface_mesh<Point> Mesh;

static Mesh read_obj(std::istream& in) {
    Mesh m;
    std::vector<Mesh::Vertex_index> vs;
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream s(line);
        std::string tag;
        s >> tag;
        if (tag == "v") {
            double x, y, z;
            s >> x >> y >> z;
            vs.push_back(m.add_vertex(Point(x, y, z)));
        } else if (tag == "f") {
            std::vector<Mesh::Vertex_index> f;
            std::string w;
            while (s >> w) f.push_back(vs[std::stoi(w.substr(0, w.find('/'))) - 1]);
            if (m.add_face(f) == Mesh::null_face()) {
                std::cerr << "CGAL rejected a face\n";
                std::exit(1);
            }
        }
    }
    return m;
}

static void write(const Mesh& m, int level) {
    std::printf("level %d vertices %zu faces %zu\n", level, (size_t)m.number_of_vertices(),
                (size_t)m.number_of_faces());
    std::vector<int> id(m.num_vertices(), -1);
    int n = 0;
    for (auto v : m.vertices()) {
        id[v.idx()] = n++;
        const Point& p = m.point(v);
        std::printf("%.17g %.17g %.17g\n", p.x(), p.y(), p.z());
    }
    for (auto f : m.faces()) {
        std::vector<int> ix;
        for (auto v : CGAL::vertices_around_face(m.halfedge(f), m)) ix.push_back(id[v.idx()]);
        std::printf("%zu", ix.size());
        for (int i : ix) std::printf(" %d", i);
        std::printf("\n");
    }
}

int main() {
    Mesh cage = read_obj(std::cin);
    for (int level = 1; level <= 2; ++level) {
        Mesh m = cage;
        CGAL::Subdivision_method_3::DooSabin_subdivision(
            m, CGAL::parameters::number_of_iterations(level));
        m.collect_garbage();
        write(m, level);
    }
    return 0;
}
