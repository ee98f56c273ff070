// FloatGrids between OpenVDB's Python binding (pyopenvdb, Boost.Python) and
// isoz's (pybind11), in memory.
//
// pyopenvdb registers openvdb::FloatGrid with Boost.Python, held by
// std::shared_ptr. Boost.Python keeps its converter registry in
// libboost_python3xx.so, which pyopenvdb and this module both load: so this
// module can ask Boost.Python for the grid inside a pyopenvdb.FloatGrid, and
// wrap a grid of ours as one, without a file. Both sides must link the same
// libopenvdb (same ABI), which Debian's packages do. pyopenvdb must have been
// imported (it registers the converters).
#pragma once

#include <Python.h>

#include <openvdb/openvdb.h>

namespace isoz::python {

// The grid a pyopenvdb.FloatGrid holds (shared: it keeps the Python object
// alive, and must be released with the GIL held), or null for another object.
openvdb::FloatGrid::Ptr floatGridFromPyopenvdb(PyObject* object);

// A new pyopenvdb.FloatGrid holding `grid` (a new reference), or null with
// the Python error set.
PyObject* floatGridToPyopenvdb(const openvdb::FloatGrid::Ptr& grid);

}  // namespace isoz::python
