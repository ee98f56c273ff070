#include "isoz/topology.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace isoz {
namespace {

// Union-find with parity: parity(x) is x's orientation relative to its root.
class ParityUnionFind {
 public:
  explicit ParityUnionFind(std::size_t n) : parent_(n), parity_(n, 0) { std::iota(parent_.begin(), parent_.end(), 0u); }

  std::uint32_t find(std::uint32_t x) {
    // Two passes keep it iterative: find the root and the parity, then compress.
    std::uint32_t root = x;
    std::uint8_t p = 0;
    while (parent_[root] != root) p ^= parity_[root], root = parent_[root];
    std::uint8_t rest = p;  // parity from the current node to the root
    while (parent_[x] != root) {
      const std::uint32_t next = parent_[x];
      const std::uint8_t own = parity_[x];
      parent_[x] = root;
      parity_[x] = rest;
      rest ^= own;
      x = next;
    }
    return root;
  }
  std::uint8_t parity(std::uint32_t x) {
    find(x);
    return parent_[x] == x ? 0 : parity_[x];
  }
  // Joins a and b requiring parity(a) ^ parity(b) == relation; false on a contradiction.
  bool unite(std::uint32_t a, std::uint32_t b, std::uint8_t relation) {
    const std::uint32_t ra = find(a), rb = find(b);
    const std::uint8_t pa = parity(a), pb = parity(b);
    if (ra == rb) return (pa ^ pb) == relation;
    parent_[rb] = ra;
    parity_[rb] = std::uint8_t(pa ^ pb ^ relation);
    return true;
  }

 private:
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint8_t> parity_;
};

// One use of an undirected edge by a face.
struct EdgeUse {
  std::uint32_t lo, hi;  // lo < hi
  std::uint32_t face;
  bool forward;  // the face traverses lo -> hi
};

bool isDegenerate(const std::uint32_t* v, std::size_t n) {
  if (n < 3) return true;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if (v[i] == v[j]) return true;
  return false;
}

// Small scratch union-find over the link of one vertex.
std::size_t localFind(std::vector<std::size_t>& parent, std::size_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

MeshTopology computeTopology(const PolygonMesh& mesh) {
  MeshTopology t;
  const std::size_t nv = mesh.vertexCount();
  const std::size_t nf = mesh.faceCount();
  t.faces = nf;

  std::vector<char> degenerate(nf, 0);
  std::vector<char> referenced(nv, 0);
  std::size_t corners = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    const std::uint32_t* v = mesh.face(f);
    const std::size_t n = mesh.faceSize(f);
    for (std::size_t k = 0; k < n; ++k) {
      if (v[k] >= nv)
        throw std::invalid_argument("face " + std::to_string(f) + " refers to vertex " + std::to_string(v[k]) +
                                    " of a mesh with " + std::to_string(nv) + " vertices");
      referenced[v[k]] = 1;
    }
    if (n == 3) ++t.triangles;
    if (n == 4) ++t.quads;
    if (isDegenerate(v, n)) {
      degenerate[f] = 1;
      ++t.degenerateFaces;
    } else {
      corners += n;
    }
  }
  for (std::size_t i = 0; i < nv; ++i) {
    if (!referenced[i]) continue;
    ++t.vertices;
    const Vec3& p = mesh.positions[i];
    for (int a = 0; a < 3; ++a) {
      t.bbox.min[a] = t.bbox.empty ? p[a] : std::min(t.bbox.min[a], p[a]);
      t.bbox.max[a] = t.bbox.empty ? p[a] : std::max(t.bbox.max[a], p[a]);
    }
    t.bbox.empty = false;
  }
  t.unreferencedVertices = nv - t.vertices;
  if (!t.bbox.empty) {
    const double dx = t.bbox.max[0] - t.bbox.min[0], dy = t.bbox.max[1] - t.bbox.min[1],
                 dz = t.bbox.max[2] - t.bbox.min[2];
    t.bbox.diagonal = std::sqrt(dx * dx + dy * dy + dz * dz);
  }

  // Edges: every use of an edge by a (non-degenerate) face, grouped by edge.
  std::vector<EdgeUse> uses;
  uses.reserve(corners);
  for (std::size_t f = 0; f < nf; ++f) {
    if (degenerate[f]) continue;
    const std::uint32_t* v = mesh.face(f);
    const std::size_t n = mesh.faceSize(f);
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t a = v[k], b = v[(k + 1) % n];
      uses.push_back({std::min(a, b), std::max(a, b), std::uint32_t(f), a < b});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.face < y.face;
  });

  ParityUnionFind orientation(nf);  // across edges with exactly two faces
  ParityUnionFind connected(nf);    // across every edge (parity unused)
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) ++j;
    const std::size_t count = j - i;
    ++t.edges;
    if (count == 1) ++t.boundaryEdges;
    if (count > 2) ++t.nonmanifoldEdges;
    std::size_t forward = 0;
    for (std::size_t k = i; k < j; ++k) forward += uses[k].forward;
    if (forward > 1 || count - forward > 1) t.oriented = false;
    if (count == 2) {
      // Consistent when the two faces traverse the edge in opposite directions;
      // otherwise one of them has to be flipped.
      const std::uint8_t flip = uses[i].forward == uses[i + 1].forward ? 1 : 0;
      if (!orientation.unite(uses[i].face, uses[i + 1].face, flip)) t.orientable = false;
    }
    for (std::size_t k = i + 1; k < j; ++k) connected.unite(uses[i].face, uses[k].face, 0);  // result unused
    i = j;
  }
  for (std::size_t f = 0; f < nf; ++f)
    if (!degenerate[f] && connected.find(std::uint32_t(f)) == f) ++t.components;
  uses.clear();
  uses.shrink_to_fit();

  // Vertex links: the corners of each vertex, as link edges prev -- next.
  std::vector<std::uint32_t> start(nv + 1, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    if (degenerate[f]) continue;
    const std::uint32_t* v = mesh.face(f);
    for (std::size_t k = 0; k < mesh.faceSize(f); ++k) ++start[v[k] + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::pair<std::uint32_t, std::uint32_t>> link(corners);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t f = 0; f < nf; ++f) {
      if (degenerate[f]) continue;
      const std::uint32_t* v = mesh.face(f);
      const std::size_t n = mesh.faceSize(f);
      for (std::size_t k = 0; k < n; ++k) link[fill[v[k]]++] = {v[(k + n - 1) % n], v[(k + 1) % n]};
    }
  }
  std::size_t linkedVertices = 0;  // referenced by a non-degenerate face
  std::vector<std::uint32_t> nodes;
  std::vector<unsigned> degree;
  std::vector<std::size_t> parent;
  for (std::size_t v = 0; v < nv; ++v) {
    const std::size_t b = start[v], e = start[v + 1];
    if (b == e) continue;
    ++linkedVertices;
    nodes.clear();
    for (std::size_t c = b; c < e; ++c) nodes.push_back(link[c].first), nodes.push_back(link[c].second);
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    degree.assign(nodes.size(), 0);
    parent.resize(nodes.size());
    std::iota(parent.begin(), parent.end(), std::size_t(0));
    std::size_t pieces = nodes.size();
    bool ok = true;
    for (std::size_t c = b; c < e; ++c) {
      const std::size_t x = std::lower_bound(nodes.begin(), nodes.end(), link[c].first) - nodes.begin();
      const std::size_t y = std::lower_bound(nodes.begin(), nodes.end(), link[c].second) - nodes.begin();
      if (++degree[x] > 2 || ++degree[y] > 2) ok = false;
      const std::size_t rx = localFind(parent, x), ry = localFind(parent, y);
      if (rx != ry) parent[ry] = rx, --pieces;
    }
    // A connected graph whose degrees are all at most 2 is one path or one cycle.
    if (!ok || pieces != 1) ++t.nonmanifoldVertices;
  }

  t.eulerCharacteristic = long(linkedVertices) - long(t.edges) + long(nf - t.degenerateFaces);
  t.manifold = t.nonmanifoldEdges == 0 && t.nonmanifoldVertices == 0 && t.degenerateFaces == 0;
  t.watertight = t.manifold && t.boundaryEdges == 0 && nf > 0;
  if (t.watertight && t.orientable) t.genus = (2 * long(t.components) - t.eulerCharacteristic) / 2;
  return t;
}

double signedVolume(const PolygonMesh& mesh) {
  if (mesh.faceCount() == 0) return 0;
  // Centre of the referenced vertices' bounding box.
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  bool first = true;
  for (std::uint32_t i : mesh.faceVertices) {
    if (i >= mesh.vertexCount())
      throw std::invalid_argument("a face refers to vertex " + std::to_string(i) + " of a mesh with " +
                                  std::to_string(mesh.vertexCount()) + " vertices");
    const Vec3& p = mesh.positions[i];
    for (int a = 0; a < 3; ++a) {
      lo[a] = first ? p[a] : std::min(lo[a], p[a]);
      hi[a] = first ? p[a] : std::max(hi[a], p[a]);
    }
    first = false;
  }
  const Vec3 c{(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
  const PolygonMesh tri = triangulated(mesh);
  double sum = 0;
  for (std::size_t f = 0; f < tri.faceCount(); ++f) {
    const std::uint32_t* v = tri.face(f);
    Vec3 p[3];
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a) p[k][a] = tri.positions[v[k]][a] - c[a];
    // p0 . (p1 x p2): six times the signed volume of the tetrahedron (c, p0, p1, p2).
    sum += p[0][0] * (p[1][1] * p[2][2] - p[1][2] * p[2][1]) + p[0][1] * (p[1][2] * p[2][0] - p[1][0] * p[2][2]) +
           p[0][2] * (p[1][0] * p[2][1] - p[1][1] * p[2][0]);
  }
  return sum / 6;
}

}  // namespace isoz
