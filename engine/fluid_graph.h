#pragma once
// The fluid network's planar graph (PHYSICS.md 2): vertices are particle
// centres, edges join the pairs that bound pores, and the faces of the
// graph are the fluid domains. Internal to the fluid network.
#include <cstdint>
#include <utility>
#include <vector>

namespace fracmap::engine {

class World;
struct Particles;
struct Bonds;

struct GraphEdge {
  std::uint32_t u, v;  // u < v
};

// Half-edge structure: the adjacency of each vertex in counter-clockwise
// order, the twin of each half-edge and the face on its left.
struct PoreGraph {
  std::vector<GraphEdge> edges;
  std::vector<std::uint32_t> start;   // CSR over vertices
  std::vector<std::uint32_t> nbr;     // neighbour of each half-edge
  std::vector<std::uint32_t> twin;    // index of the reverse half-edge
  std::vector<std::uint32_t> owner;   // vertex each half-edge leaves
  std::vector<std::int64_t> face;     // face on the left of each half-edge
};

struct PoreFace {
  std::vector<std::uint32_t> verts;
  double area = 0.0;  // m^2, signed (> 0: counter-clockwise, a pore)
  double cx = 0.0, cy = 0.0;
};

// Gap beyond which a broken pair no longer bounds a pore, as a multiple of
// the smallest radius. A disk of radius r can reach the line between two
// disks only through a gap of about 1.5 r or more; below one r_min no new
// contact can cross the edge, so the graph stays planar.
inline constexpr double kOpenEdgeGap = 1.0;

// Edges: intact bonds, touching contacts, and broken bonds whose disks are
// apart by less than kOpenEdgeGap r_min (an opened crack keeps its pores:
// they join through the open pair instead of merging into one polygon).
PoreGraph build_pore_graph(const World& w);

// Faces of the graph; fills g.face.
std::vector<PoreFace> trace_faces(const Particles& p, PoreGraph& g);

bool point_in_polygon(const Particles& p, const std::uint32_t* verts, std::size_t n, double x,
                      double y);

// Bond of pair (a < b) by binary search (bonds are sorted by (a, b)), or -1.
std::int64_t find_bond(const Bonds& bd, std::uint32_t a, std::uint32_t b);

// Directed half-edge key for lookups across rebuilds.
inline std::uint64_t half_edge_key(std::uint32_t u, std::uint32_t v) {
  return (static_cast<std::uint64_t>(u) << 32) | v;
}

}  // namespace fracmap::engine
