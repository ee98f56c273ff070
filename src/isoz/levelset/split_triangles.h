// Triangles cut until none is wider than the band's local search takes
// (narrow_band.h: a triangle reaches, within the half width, only the
// blocks next to its centre's). A prefix's or a --bbox decode's coarse
// cells give triangles tens to hundreds of voxels wide; cut into small
// ones, the same surface goes through the same search as a whole decode's.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace isoz::levelset {

// Cuts every edge wider than maxExtent (voxels, on some axis) at its
// midpoint, one point an edge shared by the edge's triangles, and each
// triangle into two to four by its cut edges, keeping its orientation;
// repeated until no edge is wider (each round halves the cut edges, and no
// new edge is wider than the triangle's widest). A closed, consistently
// oriented mesh stays one (no T-junction), so its pseudo-normals still
// sign the band. Throws std::length_error when the result would pass
// maxTriangles triangles.
void splitWideTriangles(std::vector<std::array<float, 3>>& points, std::vector<std::array<std::uint32_t, 3>>& triangles,
                        float maxExtent, std::size_t maxTriangles);

}  // namespace isoz::levelset
