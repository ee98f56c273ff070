// The options of `isoz encode`, shared by its single-file, batch and
// sequence forms.
#pragma once

#include <string>
#include <vector>

#include "isoz/codec.h"
#include "isoz/encode.h"
#include "isoz/input.h"

namespace isoz::cli {

struct EncodeArgs {
  std::string input, output, grid, inside, dims, type, contexts = "isoz", placement;
  int binsTangent = EncodeOptions().binsTangent, binsNormal = EncodeOptions().binsNormal;
  double error = 0;
  bool errorGiven = false, binsGiven = false;
  bool noGeometry = false;
  bool nearestBins = false;  // no rate-distortion optimised tangent bins
  int brickLevel = -1, threads = 0;
  double iso = 0;
  bool isoGiven = false;
  int resolution = 256;
  bool resolutionGiven = false, signGiven = false;  // meshes only: an error with another input
  std::string sign = "auto";                        // meshes: auto|closed|winding|shell
  double shell = 0.5;                               // meshes, --sign shell: half-width in voxels
  bool shellGiven = false;
  bool strict = false;                      // a mesh whose surface is not all encoded is an error
  double vdbMemoryMiB = 0, vdbSeconds = 0;  // 0: the defaults of VdbReadLimits
  bool vdbInProcess = false;
  bool listGrids = false;  // --list-grids: list the .vdb's grids, encode nothing
  bool json = false, quiet = false;
  std::vector<std::string> inputs;  // as given (a batch when several: batch.h)
  bool batch = false;               // one file of a batch: write it, print nothing
  bool sequence = false;            // the inputs are frames: one .isozs
  int keyInterval = 30;
  bool noMotion = false;
  bool alwaysInter = false;
  bool noGeometryReference = false;
  bool noReferenceTangents = false;
  bool tangentFlags = false;
  bool noSmoothMotion = false;
  bool noRefinedReferences = false;
  bool noClampedTangents = false;
  int motionBlockLog2 = -1;
};

// The input and encoding options the arguments describe, checked
// (UsageError for a bad value or combination; EncodeOptions::validate).
InputOptions inputOptions(const EncodeArgs& a);
InputEncodeOptions encodeOptions(const EncodeArgs& a);

// UsageError when an option of one input kind (--sign, --dims, --grid...) is
// given with `path`, an input of another kind: it would do nothing.
void checkOptionsApply(const EncodeArgs& a, const std::string& path);

// isoz encode --sequence (encode_sequence.cpp).
int encodeSequence(const EncodeArgs& a);

}  // namespace isoz::cli
