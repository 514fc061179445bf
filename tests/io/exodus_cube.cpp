// See exodus_cube.h.
#include "exodus_cube.h"

#include <exodusII.h>

#include <stdexcept>

namespace ugvr::test {

namespace {

void ok(int status, const char* what) {
    if (status < 0) throw std::runtime_error(std::string("the Exodus library refused ") + what);
}

} // namespace

ExoModel exoCube(bool tetra) {
    ExoModel m;
    for (int k = 0; k <= 2; ++k)
        for (int j = 0; j <= 2; ++j)
            for (int i = 0; i <= 2; ++i) m.x.push_back(i), m.y.push_back(j), m.z.push_back(k);
    auto node = [](int i, int j, int k) { return static_cast<std::int64_t>(1 + i + 3 * j + 9 * k); };
    // Kuhn's split of a cube into 6 tetrahedra around its diagonal 0-6 (conforming between translated cubes).
    static const int kKuhn[6][4] = {{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}};
    ExoBlockSpec b{1, tetra ? "TETRA" : "HEX8", tetra ? 4 : 8, {}};
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i) {
                const std::int64_t h[8] = {node(i, j, k),     node(i + 1, j, k),     node(i + 1, j + 1, k),     node(i, j + 1, k),
                                           node(i, j, k + 1), node(i + 1, j, k + 1), node(i + 1, j + 1, k + 1), node(i, j + 1, k + 1)};
                if (!tetra) {
                    b.conn.insert(b.conn.end(), h, h + 8);
                    continue;
                }
                for (const auto& t : kKuhn)
                    for (const int v : t) b.conn.push_back(h[v]);
            }
    m.blocks.push_back(b);
    return m;
}

std::vector<int> manualSide(const std::string& type, int side) {
    static const std::vector<std::vector<int>> kTetra{{1, 2, 4}, {2, 3, 4}, {1, 4, 3}, {1, 3, 2}};
    static const std::vector<std::vector<int>> kHex{{1, 2, 6, 5}, {2, 3, 7, 6}, {3, 4, 8, 7}, {1, 5, 8, 4}, {1, 4, 3, 2}, {5, 6, 7, 8}};
    static const std::vector<std::vector<int>> kWedge{{1, 2, 5, 4}, {2, 3, 6, 5}, {1, 4, 6, 3}, {1, 3, 2}, {4, 5, 6}};
    static const std::vector<std::vector<int>> kPyramid{{1, 2, 5}, {2, 3, 5}, {3, 4, 5}, {1, 5, 4}, {1, 4, 3, 2}};
    const std::vector<std::vector<int>>& t = type.rfind("TET", 0) == 0 ? kTetra : type.rfind("HEX", 0) == 0 ? kHex
                                           : type.rfind("WEDGE", 0) == 0 ? kWedge : kPyramid;
    return side >= 1 && side <= static_cast<int>(t.size()) ? t[static_cast<std::size_t>(side - 1)] : std::vector<int>{};
}

ExoSideSet sidesWhere(const ExoModel& model, std::int64_t id, const std::string& name,
                      const std::function<bool(double, double, double)>& on) {
    ExoSideSet s{id, name, {}, {}};
    std::int64_t element = 0;
    for (const ExoBlockSpec& b : model.blocks) {
        const std::size_t n = b.conn.size() / static_cast<std::size_t>(b.nodesPerElement);
        for (std::size_t e = 0; e < n; ++e) {
            ++element;
            for (int side = 1;; ++side) {
                const std::vector<int> local = manualSide(b.type, side);
                if (local.empty()) break;
                bool all = true;
                for (const int l : local) {
                    const auto p = static_cast<std::size_t>(b.conn[e * static_cast<std::size_t>(b.nodesPerElement) + static_cast<std::size_t>(l - 1)] - 1);
                    all = all && on(model.x[p], model.y[p], model.z[p]);
                }
                if (!all) continue;
                s.elements.push_back(element);
                s.sides.push_back(side);
            }
        }
    }
    return s;
}

void writeExoModel(const std::string& path, const ExoModel& m) {
    int cpu = 8, io = 8;
    const int id = ex_create(path.c_str(), EX_CLOBBER, &cpu, &io);
    if (id < 0) throw std::runtime_error("cannot create " + path);
    ex_set_int64_status(id, EX_ALL_INT64_API);
    std::int64_t elements = 0;
    for (const auto& b : m.blocks) elements += static_cast<std::int64_t>(b.conn.size()) / b.nodesPerElement;
    ok(ex_put_init(id, "side sets", 3, static_cast<std::int64_t>(m.x.size()), elements, static_cast<std::int64_t>(m.blocks.size()), 0,
                   static_cast<std::int64_t>(m.sideSets.size())),
       "the header");
    ok(ex_put_coord(id, m.x.data(), m.y.data(), m.z.data()), "the coordinates");
    for (const auto& b : m.blocks) {
        ok(ex_put_block(id, EX_ELEM_BLOCK, b.id, b.type.c_str(), static_cast<std::int64_t>(b.conn.size()) / b.nodesPerElement, b.nodesPerElement, 0, 0, 0),
           "a block");
        ok(ex_put_conn(id, EX_ELEM_BLOCK, b.id, b.conn.data(), nullptr, nullptr), "a connectivity");
    }
    std::vector<std::string> names;
    for (const auto& s : m.sideSets) {
        ok(ex_put_set_param(id, EX_SIDE_SET, s.id, static_cast<std::int64_t>(s.elements.size()), 0), "a side set's parameters");
        ok(ex_put_set(id, EX_SIDE_SET, s.id, s.elements.data(), s.sides.data()), "a side set");
        names.push_back(s.name);
    }
    if (!names.empty()) {
        std::vector<char*> p;
        for (auto& n : names) p.push_back(n.data());
        ok(ex_put_names(id, EX_SIDE_SET, p.data()), "the side set names");
    }
    char t[] = "T", c[] = "c";
    char* nodal[] = {t};
    char* element[] = {c};
    ok(ex_put_variable_param(id, EX_NODAL, 1), "the nodal variables");
    ok(ex_put_variable_names(id, EX_NODAL, 1, nodal), "the nodal variable names");
    ok(ex_put_variable_param(id, EX_ELEM_BLOCK, 1), "the element variables");
    ok(ex_put_variable_names(id, EX_ELEM_BLOCK, 1, element), "the element variable names");
    std::vector<int> truth(m.blocks.size(), 1);
    ok(ex_put_truth_table(id, EX_ELEM_BLOCK, static_cast<int>(m.blocks.size()), 1, truth.data()), "the truth table");
    const double time = 0;
    ok(ex_put_time(id, 1, &time), "the time");
    std::vector<double> v(m.x.size());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = m.x[i] + 2 * m.y[i] + 3 * m.z[i];
    ok(ex_put_var(id, 1, EX_NODAL, 1, 1, static_cast<std::int64_t>(v.size()), v.data()), "T");
    double next = 0;
    for (const auto& b : m.blocks) {
        std::vector<double> cv(b.conn.size() / static_cast<std::size_t>(b.nodesPerElement));
        for (double& x : cv) x = next++;
        ok(ex_put_var(id, 1, EX_ELEM_BLOCK, 1, b.id, static_cast<std::int64_t>(cv.size()), cv.data()), "c");
    }
    ok(ex_close(id), "closing the file");
}

} // namespace ugvr::test
