// The only translation unit that includes Boost.Python (see pyopenvdb_bridge.h).
#include "pyopenvdb_bridge.h"

#include <boost/python.hpp>

namespace isoz::python {

namespace bp = boost::python;

openvdb::FloatGrid::Ptr floatGridFromPyopenvdb(PyObject* object) {
  bp::object o{bp::handle<>(bp::borrowed(object))};
  bp::extract<openvdb::FloatGrid::Ptr> grid(o);
  if (!grid.check()) return nullptr;
  return grid();
}

PyObject* floatGridToPyopenvdb(const openvdb::FloatGrid::Ptr& grid) {
  try {
    bp::object o(grid);
    return bp::incref(o.ptr());
  } catch (const bp::error_already_set&) {
    return nullptr;  // the Python error is set (no converter: pyopenvdb not imported)
  }
}

}  // namespace isoz::python
