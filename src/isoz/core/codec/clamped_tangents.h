// Format 3.4, features bit 0: clamped reference tangents (issue 33).
//
// A vertex that takes its reference's tangent coordinates (3.1; with 3.3
// also from a neighbouring cell's reference) codes only its normal bin, and
// in 3.1-3.3 may land outside its own Dual Contouring cell: the tangents
// come from the previous frame, and a surface that moves along itself
// carries them away, so the vertex slides along the surface (the frame's
// quarter-voxel bound sees only the distance across it). Two defects follow:
// the Hausdorff distance grows (docs/notes/2026-12-24-format-3.3.md), and
// four such vertices around one edge can fall on one line, a face of zero
// area (docs/notes/2026-12-24-zero-area-quad.md).
//
// With the feature, the decoder places such a vertex strictly inside its
// cell shrunk by kCellClampMargin on every side (clampIntoCell): first by
// sliding it along its frame's tangent plane towards the point of that
// plane over its sheet's origin (so the normal coordinate its bin codes is
// kept), and where that point itself lies outside the shrunk cell, or to
// absorb rounding, by clamping each cell axis. Four vertices strictly inside
// the four cells around an edge are never on one line (seen along the edge,
// no line meets the four open quadrants), so no such quad has zero area.
//
// The encoder and the decoder call the same function on the same doubles,
// so they place every vertex alike, bit for bit. The encoder then chooses
// such a vertex's normal bin for where the clamp puts it
// (clampedNormalBin). docs/FORMAT.md, "Clamped reference tangents (3.4)".
#pragma once

#include <array>
#include <cstdint>

#include "isoz/core/codec/geometry_params.h"
#include "isoz/core/codec/local_frame.h"
#include "isoz/core/util/vec3.h"

namespace isoz {

// The margin, in voxels, that a clamped vertex keeps from every face of its
// cell: 1/1024 (exact in binary, so lattice + margin is exact). Small: an
// input vertex may lie on its cell's face (Dual Contouring's point is kept
// in its cell), and 1/16 moved so many of them that on Enright 240 the
// frames took 20% more bytes at a larger distance
// (docs/notes/2026-12-24-format-3.4.md); any margin above 0 keeps the
// vertex strictly inside.
constexpr double kCellClampMargin = 1.0 / 1024;

// The cell-local position (0..1 per axis in a unit cell) of a vertex whose
// frame residual is `residual` (its tangents its reference's, already in the
// tangent range), kept inside [margin, 1 - margin] on every axis (see the
// header comment). A NaN coordinate (a hostile stream's range) goes to the
// low side.
Vec3 clampIntoCell(const LocalFrame& frame, const Vec3& residual);

// Encoder: the normal bin for a vertex with tangents `tx`, `ty` that the
// clamp moves: of the bins in order of their distance from `bin`, the first
// whose clamped position lies within half a bin of the plane through `input`
// (cell-local) with unit normal `normal`, else the one nearest that plane;
// `bin` where the clamp does not move the vertex.
int clampedNormalBin(const LocalFrame& frame, const GeometryParams& params, double tx, double ty, int bin,
                     const Vec3& input, const Vec3& normal);

}  // namespace isoz
