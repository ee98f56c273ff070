// The words a report uses for a stream header's enums (`isoz info`, the
// decoder-only `isoz-decode info`, `isoz encode`'s summary), in one place so
// that every report says the same.
#pragma once

#include "isoz/core/format/stream_format.h"

namespace isoz {

inline const char* insideName(Inside inside) { return inside == Inside::Below ? "below" : "above"; }

inline const char* schemeName(ContextScheme scheme) { return scheme == ContextScheme::Paper ? "paper" : "isoz"; }

inline const char* sourceName(SourceKind source) {
  switch (source) {
    case SourceKind::LevelSet:
      return "level set";
    case SourceKind::FogVolume:
      return "fog volume";
    case SourceKind::RawVolume:
      return "raw volume";
    case SourceKind::Mesh:
      return "scan-converted mesh";
    case SourceKind::Unknown:
      break;
  }
  return "unknown";
}

}  // namespace isoz
